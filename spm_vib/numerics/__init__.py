"""Numerics: compiled kernels, stacked linear algebra, rotations and screws."""
