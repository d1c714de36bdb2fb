"""The package's version: the one place it is set (pyproject reads it, table files
record it), importable without loading the runtime."""

__version__ = "0.1.0"
