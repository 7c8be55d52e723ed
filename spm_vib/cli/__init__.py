"""The spm-vib command line."""

from .app import main

__all__ = ["main"]
