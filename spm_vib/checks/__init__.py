"""Cross-checks of a robot's models, and the independent references from Pinocchio."""
