"""spm_vib: vibration analysis of spatial parallel robots on Pinocchio."""
