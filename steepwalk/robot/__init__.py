"""The HyQ robot: leg naming, the URDF, the Pinocchio model, leg kinematics, MJCF generation."""
