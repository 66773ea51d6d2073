"""FMU sources: one folder per component, the shared maths in ``common``."""
