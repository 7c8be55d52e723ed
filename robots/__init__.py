"""Bundled robot descriptions (URDF and spec files); data only."""
