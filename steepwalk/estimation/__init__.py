"""What the robot knows: leg odometry, foot forces from joint torques, contact detection."""
