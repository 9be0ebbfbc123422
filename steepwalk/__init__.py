"""steepwalk: quasi-static quadruped walking on high-slope terrain.

An implementation of Focchi, Del Prete et al., "High-slope Terrain Locomotion for
Torque-Controlled Quadruped Robots" (Autonomous Robots, 2017) on MuJoCo (the world) and
Pinocchio (the controller's model).
"""

__version__ = "0.1.0"
