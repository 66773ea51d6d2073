"""The components in C99: native FMUs that need no Python on the importing machine (build.py)."""
