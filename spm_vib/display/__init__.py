"""What the user sees: the meshcat viewer, plots, URDF visuals and output files."""
