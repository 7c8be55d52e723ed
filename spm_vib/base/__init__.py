"""Foundations every layer uses: the exception tree, conventions, poses, argument checks."""
