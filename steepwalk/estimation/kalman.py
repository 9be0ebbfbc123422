"""A linear Kalman filter (predict, update in Joseph form): the base estimator's core.

With state ``x`` (n,) and covariance ``P`` (n, n), a prediction with transition ``F``, input
``u`` and process noise ``Q`` is

    x <- F x + u,        P <- F P F^T + Q,

and an update with measurement ``z = H x + v``, ``v ~ N(0, R)``, is

    S = H P H^T + R,     K = P H^T S^-1,     x <- x + K (z - H x),
    P <- (I - K H) P (I - K H)^T + K R K^T          (Joseph form),

which keeps ``P`` symmetric and positive semi-definite in floating point, where the short form
``(I - K H) P`` drifts (the two are equal for the optimal ``K``). The filter is written here
(a dozen lines, tested against these equations) rather than taken from a library: the estimator
calls it at 1 kHz with fixed-size matrices it fills in place.
"""

from __future__ import annotations

import numpy as np


class LinearKalmanFilter:
    """State and covariance of a linear Gaussian model, updated in place.

    Args:
        x0: initial state (n,).
        P0: initial covariance (n, n), symmetric positive definite.

    Attributes:
        x: the state estimate (n,).
        P: its covariance (n, n).
        innovation: the last update's ``z - H x`` (before the update).
    """

    def __init__(self, x0: np.ndarray, P0: np.ndarray) -> None:
        x0 = np.array(x0, dtype=float)
        P0 = np.array(P0, dtype=float)
        n = x0.shape[0]
        if x0.ndim != 1 or P0.shape != (n, n):
            raise ValueError(f"x0 has shape {x0.shape} and P0 {P0.shape}; expected (n,), (n, n)")
        if not (np.all(np.isfinite(x0)) and np.all(np.isfinite(P0))):
            raise ValueError("x0 and P0 must be finite")
        self.x = x0
        self.P = 0.5 * (P0 + P0.T)
        self.innovation = np.zeros(0)
        self._I = np.eye(n)

    def predict(self, F: np.ndarray, Q: np.ndarray, u: np.ndarray | None = None) -> None:
        """``x <- F x + u``, ``P <- F P F^T + Q``."""
        self.x = F @ self.x if u is None else F @ self.x + u
        self.P = F @ self.P @ F.T + Q

    def update(self, H: np.ndarray, z: np.ndarray, R: np.ndarray) -> np.ndarray:
        """Fuse ``z = H x + v``, ``v ~ N(0, R)`` (Joseph form); return the gain ``K``."""
        P = self.P
        PHt = P @ H.T
        S = H @ PHt + R
        K = np.linalg.solve(S, PHt.T).T  # S symmetric: K = P H^T S^-1
        self.innovation = z - H @ self.x
        self.x = self.x + K @ self.innovation
        A = self._I - K @ H
        self.P = A @ P @ A.T + K @ R @ K.T
        return K


__all__ = ["LinearKalmanFilter"]
