"""Playful: a toolchain for the Playful reactive scripting language for robot behavior."""

__version__ = "0.1.0"
