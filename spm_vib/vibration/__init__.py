"""Vibration model: deformation Jacobian, K, C, modes, responses and the VRI (Eq. 27-55)."""
