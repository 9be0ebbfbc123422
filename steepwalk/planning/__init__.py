"""Motion generation: splines, support triangles, swing trajectories, the static-walk machine."""
