"""The mechanism: tree kinematics, assembly, chain kinematics, wrench systems, dynamics, loading."""
