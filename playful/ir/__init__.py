"""The JSON IR (SPEC §6): lowering, serialisation, schema."""
