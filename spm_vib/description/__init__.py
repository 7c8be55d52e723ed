"""Robot descriptions: spec format, URDF + spec -> :class:`Mechanism`, the parametric builder."""
