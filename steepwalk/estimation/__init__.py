"""What the robot knows: leg odometry, foot forces from torques, contact detection.

The estimator's settings (``estimation.config``) live here too.
"""
