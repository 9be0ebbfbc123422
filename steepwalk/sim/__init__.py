"""The simulated world: the Backend boundary, the MuJoCo backend and its world.

The world's MJCF from the terrain (``sim.world``), contact checks, videos, and the ``[sim]`` and
``[nuisance]`` settings (``sim.config``).
"""
