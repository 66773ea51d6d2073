"""Maths shared by the FMUs, packed into each FMU's resources.

Standard library only: these modules run inside FMUs loaded by hosts that
need no Python packages (see docs/interop.md). Vectors are lists of floats,
matrices lists of rows; for 3- and 6-vectors this is faster than numpy.
"""
