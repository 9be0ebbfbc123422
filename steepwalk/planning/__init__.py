"""Motion generation: splines, support triangles, swings, the static-walk machine.

The ``[gait]`` settings (``planning.config``) live here too.
"""
