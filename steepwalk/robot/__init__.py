"""The robot: description, URDF, Pinocchio model, leg kinematics and IK, its MJCF.

The description (legs, limits, feet, hips) is the boundary the layers above read; the
``[robot]`` settings (``robot.config``) live here too.
"""
