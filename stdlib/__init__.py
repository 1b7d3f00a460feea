"""The Playful standard library (installed as ``playful.stdlib``): vocabularies and ``.play`` libraries.

This directory is on the include search path of every program.
"""
