"""Physical constants shared by the world and the controller, defined once.

The simulator's gravity (the generated MJCF's ``<option gravity>``), the controller's (the
desired wrench of eq. 5, the force bounds), the mock backend's and the metrics' all come from
here; Pinocchio's model has the same value by default (``model.gravity``). Compiled kernels
(``control/centroidal_pd.py``) freeze the value when numba compiles them, and numba's cache does
not see an edit here: after changing it, run ``make clean-cache``.
"""

from __future__ import annotations

GRAVITY_M_S2 = 9.81
"""Magnitude of gravity, m/s^2, along world -z (z is up in every frame of steepwalk)."""

__all__ = ["GRAVITY_M_S2"]
