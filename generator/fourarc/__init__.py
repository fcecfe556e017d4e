"""fourarc: OpenSCAD code generation for harmonic drives with a four-arc wave generator."""

__version__ = "0.1.0"
