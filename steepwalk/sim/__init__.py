"""The simulated world: the Backend boundary, the MuJoCo backend, terrains, contact settings."""
