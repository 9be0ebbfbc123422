"""The ground-reaction-force QP of eq. (7)-(10), stateless and as a warm-started controller.

Problem (eq. 8), for ``c >= 1`` stance feet (Remark 2) with stacked forces ``f`` (3c,), world
frame, N, the force of the ground on the robot::

    minimise    (A f - b)^T S (A f - b) + alpha f^T W f
    subject to  the friction pyramid and normal bounds of eq. (10)  (friction.py)
                optionally  -tau_max <= -J_leg,i^T f_i <= tau_max   (hard joint-torque limits)

with ``A = [I ... I; [p_1 x] ... [p_c x]]`` (6, 3c) of eq. (7): ``A f`` is the net force and the
net moment about the CoM, ``p_i`` the foot position minus the CoM, world frame. ``b`` is the
desired wrench, ``(m (xdd_des + [0, 0, 9.81]), I_G wd_des)``. In QP form, ``H = A^T S A + alpha
W`` and ``g = -A^T S b`` (the factor 2 of both terms cancels).

Status values (:class:`GrfStatus`, a ``str`` enum, so ``result.status == "optimal"`` works):

* ``"optimal"``: the solver found the optimum and ``A f`` matches ``b`` within the tolerance
  ``|A f - b|_S <= wrench_rtol |b|_S + wrench_atol`` (S-weighted norms);
* ``"best_effort"``: the solver found the optimum but ``b`` is not reachable under the
  constraints (or not within the tolerance): the constrained least-squares best effort of
  Remark 4. The forces still satisfy every constraint;
* ``"fallback"``: the solver failed (or returned non-finite numbers). The forces are then the last
  good solution of the same stance (controller only, clamped into the current bounds) or the safe
  default: forces along the contact normals whose magnitudes best balance ``b`` in the
  least-squares sense, clipped to the normal bounds (the gravity-balancing distribution).
  A fallback satisfies the pyramid and normal bounds but not necessarily the torque-limit rows.

Units: forces N, positions m, moments Nm, torques Nm, times s.
"""

from __future__ import annotations

import enum
import math
import threading
import time
from collections.abc import Hashable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from steepwalk.control.friction import (
    DEFAULT_FACETS,
    block_diagonal_view,
    check_facets,
    contact_tangents,
    face_mu,
    facet_directions,
    pyramid_bounds,
    pyramid_rows,
)
from steepwalk.control.qp_solvers import QpProblem, QpSolution, QpSolver, make_solver

DEFAULT_S = np.array([5.0, 5.0, 10.0, 10.0, 10.0, 10.0])
"""Diagonal of the wrench weights S, Table 1."""

DEFAULT_ALPHA = 0.01
"""Weight of the regulariser, Table 1."""

WRENCH_RTOL = 1e-2
"""Relative S-weighted wrench residual above which a solution is flagged ``best_effort``."""

WRENCH_ATOL = 1.0
"""Absolute S-weighted wrench residual allowance, sqrt(weight) x (N or Nm)."""

NORMAL_TOL = 1e-6
"""Allowed deviation of each normal's norm from 1."""


class GrfStatus(enum.StrEnum):
    """Outcome of a GRF solve; see the module docstring."""

    OPTIMAL = "optimal"
    BEST_EFFORT = "best_effort"
    FALLBACK = "fallback"


@njit(cache=True, inline="always")
def normal_force_lower_bound(f_min: float, f_max: float) -> float:
    """Lower bound of a contact's normal force: ``f_min`` clipped to its ``f_max``.

    While a foot is unloaded or loaded its ``f_max`` is splined through 0 (section 3), below the
    constant ``f_min`` of eq. (8): the bounds then become ``[f_max, f_max]``. A NaN ``f_max``
    stays NaN (as ``np.minimum``, the array form used where whole rows are set at once).
    """
    return f_max if (f_max < f_min or f_max != f_max) else f_min


@dataclass(slots=True)
class GrfResult:
    """The forces and diagnostics of one GRF solve.

    Attributes:
        forces: (c, 3) ground reaction forces, world frame, N, force of the ground on the robot.
        status: :class:`GrfStatus`.
        wrench: (6,) achieved wrench ``A f``: net force (N) then moment about the CoM (Nm), world.
        residual: (6,) ``A f - b``, N and Nm.
        residual_norm_s: S-weighted norm of ``residual``.
        iterations: solver iterations (0 on a fallback without a solve).
        solve_time_s: wall time of the solver call, s.
        total_time_s: wall time of build + solve + diagnostics, s.
        solver: solver name.
        message: the solver's status text (why a fallback happened).
    """

    forces: np.ndarray
    status: GrfStatus
    wrench: np.ndarray
    residual: np.ndarray
    residual_norm_s: float
    iterations: int
    solve_time_s: float
    total_time_s: float
    solver: str
    message: str


# -- compiled kernels of the per-cycle build and diagnostics ----------------------------------
@njit(cache=True)
def _build_kernel(p, NS, Rw, B, W, alpha, H, rebuild_H, b, g) -> None:
    """The fast build's arithmetic (see :class:`_Workspace`) in one compiled call.

    With ``rebuild_H``: ``A`` of eq. (7) from the foot positions ``p`` (c, 3) (identity blocks,
    then ``[p_i x]``), ``-S A = NS @ A`` and ``R A = Rw @ A`` (zero entries of ``NS``, ``Rw``
    skipped), all into the top 18 rows of ``B``; then ``H = B[12:]^T B[12:]`` (``A^T S A + alpha
    I``) or, with a ``W``, ``H = (R A)^T (R A) + alpha W``. Always ``g = b @ (-S A)``.
    """
    n = H.shape[0]
    if rebuild_H:
        for i in range(p.shape[0]):
            px, py, pz = p[i, 0], p[i, 1], p[i, 2]
            o = 3 * i
            for r in range(3):
                for k in range(3):
                    B[r, o + k] = 1.0 if r == k else 0.0
            B[3, o], B[3, o + 1], B[3, o + 2] = 0.0, -pz, py
            B[4, o], B[4, o + 1], B[4, o + 2] = pz, 0.0, -px
            B[5, o], B[5, o + 1], B[5, o + 2] = -py, px, 0.0
        for r in range(6):
            for j in range(n):
                B[6 + r, j] = 0.0
                B[12 + r, j] = 0.0
            for k in range(6):
                ns, rw = NS[r, k], Rw[r, k]
                if ns != 0.0:
                    for j in range(n):
                        B[6 + r, j] += ns * B[k, j]
                if rw != 0.0:
                    for j in range(n):
                        B[12 + r, j] += rw * B[k, j]
        for i in range(n):
            for j in range(n):
                acc = 0.0
                for r in range(12, 18):
                    acc += B[r, i] * B[r, j]
                if W is None:
                    if i == j:
                        acc += B[18 + i, i] * B[18 + i, i]
                else:
                    acc += W[i, j] * alpha
                H[i, j] = acc
    for j in range(n):
        acc = 0.0
        for r in range(6):
            acc += b[r] * B[6 + r, j]
        g[j] = acc


@njit(cache=True)
def _residual_kernel(A, x, b, s_diag, wrench, residual) -> float:
    """``wrench = A x``, ``residual = wrench - b``; returns ``|residual|_S^2`` (diagonal S)."""
    r2 = 0.0
    for r in range(6):
        acc = 0.0
        for j in range(x.shape[0]):
            acc += A[r, j] * x[j]
        wrench[r] = acc
        residual[r] = acc - b[r]
        r2 += residual[r] * s_diag[r] * residual[r]
    return r2


# -- workspace: preallocated buffers for one contact count ------------------------------------
def _bound_key(value: Any) -> Any:
    """A cheap equality key of a scalar or per-contact bound (the value, or dtype and bytes)."""
    if type(value) is float or type(value) is int:
        return value
    arr = np.asarray(value)
    return (arr.dtype.char, arr.shape, arr.tobytes())


class _Workspace:
    """Buffers and index arrays of the QP for ``c`` contacts, built once, rewritten per cycle.

    Fast build (:meth:`build`, one compiled kernel): with ``S = R^T R`` (R = diag(sqrt(s)) for a
    diagonal S), ``A``, ``-S A`` and ``R A`` are written into the top 18 rows of ``B``; below
    them sit the constant rows ``sqrt(alpha) I``, so ``H = A^T S A + alpha I = B[12:]^T B[12:]``
    and ``g = -A^T S b = b @ (-S A)``. ``H`` is rebuilt (and uploaded to
    the solver, which refactors it) only when the foot positions or ``W`` changed; the pyramid
    rows, normal bounds and torque rows only when their inputs changed. :meth:`build_reference`
    is the straightforward build, kept for the tests.

    The pyramid has ``facets + 1`` rows per contact (friction.py; 5 for eq. 10); with
    ``inscribed`` its faces are at ``mu cos(pi / facets)`` (``self.mu`` holds that ``mu_face``).
    """

    def __init__(
        self, c: int, torque_rows: bool, facets: int = DEFAULT_FACETS, inscribed: bool = False
    ) -> None:
        self.c = c
        self.n = n = 3 * c
        self.facets = facets
        self.inscribed = inscribed
        self.rpc = rpc = facets + 1
        self.m_pyr = m_pyr = rpc * c
        self.m = m = m_pyr + (3 * c if torque_rows else 0)
        self.torque_rows = torque_rows
        # vec(A) = L @ (p_1, ..., p_c, 1): the identity blocks and the skew blocks [p_i x] of
        # eq. (7) as one linear map of the stacked foot positions (A[3 + r, 3 i + k] = sign *
        # p_i[j]); the reference build uses it, the fast build writes the same A in closed form.
        self.pe = np.zeros(n + 1)
        self.pe[n] = 1.0
        self.pe_p = self.pe[:n].reshape(c, 3)
        L = np.zeros((6 * n, n + 1))
        pattern = [(0, 1, 2, -1.0), (0, 2, 1, 1.0), (1, 0, 2, 1.0), (1, 2, 0, -1.0),
                   (2, 0, 1, -1.0), (2, 1, 0, 1.0)]  # fmt: skip
        for i in range(c):  # once per workspace
            for k in range(3):
                L[k * n + 3 * i + k, n] = 1.0
            for r, k, j, sign in pattern:
                L[(3 + r) * n + 3 * i + k, 3 * i + j] = sign
        self.L = L
        # B = [A; -S A; R A; sqrt(alpha) I], (18 + n, n); see the class docstring.
        self.B = np.zeros((18 + n, n))
        self.A = self.B[:6]
        self.A_flat = self.A.reshape(-1)
        self.NSA = self.B[6:12]  # -S A
        self.RA = self.B[12:18]  # R A
        self.NS = np.empty((6, 6))  # -S
        self.Rw = np.empty((6, 6))  # R, S = R^T R
        self.key_weights: tuple | None = None
        self.key_p: bytes | None = None
        self.key_W: bytes | None = None
        self.key_J: bytes | None = None
        self.key_tau: Any = None
        self.SA = np.empty((6, n))
        self.H = np.empty((n, n))
        self.H_diag = self.H.reshape(-1)[:: n + 1]
        self.Wa = np.empty((n, n))
        self.g = np.empty(n)
        self.C = np.zeros((m, n))
        self.lower = np.empty(m)
        self.upper = np.empty(m)
        self.rows = block_diagonal_view(self.C[:m_pyr], c, rpc, 3)
        pyramid_bounds(0.0, 0.0, c, self.lower[:m_pyr], self.upper[:m_pyr], facets=facets)
        self.lower_fn = self.lower[facets:m_pyr:rpc]
        self.upper_fn = self.upper[facets:m_pyr:rpc]
        if torque_rows:
            self.torque_view = block_diagonal_view(self.C[m_pyr:], c, 3, 3)
            self.tau_up = self.upper[m_pyr:].reshape(c, 3)
            self.tau_lo = self.lower[m_pyr:].reshape(c, 3)
        self.t1 = np.empty((c, 3))
        self.t2 = np.empty((c, 3))
        self.key_rows: tuple = ()
        self.key_bounds: Any = None
        self.mu = np.empty(c)  # mu_face of the face rows
        self.problem = QpProblem(self.H, self.g, self.C, self.lower, self.upper, 0, 0, 0)
        self.last_solution: QpSolution | None = None

    def forget_keys(self) -> None:
        """Make the next :meth:`build` rewrite everything (after another writer changed it)."""
        self.key_p = self.key_W = self.key_J = None
        self.key_tau = self.key_bounds = None
        self.key_rows = ()

    def use_weights(self, s_diag: np.ndarray | None, S: np.ndarray | None, alpha: float) -> None:
        """Set the weights' rows of ``B`` if they differ from the last ones."""
        key_w = (s_diag.tobytes() if s_diag is not None else S.tobytes(), s_diag is None, alpha)
        if key_w != self.key_weights:
            self._set_weights(s_diag, S, alpha)
            self.key_weights = key_w

    def _set_weights(self, s_diag: np.ndarray | None, S: np.ndarray | None, alpha: float) -> None:
        """Set ``-S``, ``R`` and the ``sqrt(alpha) I`` rows of ``B`` for new weights (rare)."""
        n = self.n
        if s_diag is not None:
            S_mat = np.diag(s_diag)
            R = np.diag(np.sqrt(s_diag))
        else:
            S_mat = S
            R = np.linalg.cholesky(S).T  # S = R^T R
        eye = np.eye(n)
        np.negative(S_mat, out=self.NS)
        self.Rw[...] = R
        self.B[18:] = math.sqrt(alpha) * eye
        self.key_p = None  # H must be rebuilt

    def build(
        self,
        p: np.ndarray,
        normals: np.ndarray,
        b: np.ndarray,
        mu: Any,
        f_min: Any,
        f_max: Any,
        s_diag: np.ndarray | None,
        S: np.ndarray | None,
        W: np.ndarray | None,
        alpha: float,
        J_legs: np.ndarray | None,
        tau_max: Any,
    ) -> None:
        """Write H, g, C, lower, upper of the QP for this cycle in place (no large allocation).

        Only what changed is rewritten, and the problem's revision counters say what was.
        """
        self.use_weights(s_diag, S, alpha)
        key_p = p.tobytes()
        key_W = W.tobytes() if W is not None else None
        if key_p != self.key_p or key_W != self.key_W:
            # A, -S A, R A, H and g = -A^T S b, compiled.
            _build_kernel(p, self.NS, self.Rw, self.B, W, alpha, self.H, True, b, self.g)
            self.key_p, self.key_W = key_p, key_W
            self.problem.H_revision += 1
        else:
            np.dot(b, self.NSA, out=self.g)  # g = -A^T S b (one call beats the kernel's unboxing)
        self._build_constraints(normals, mu, f_min, f_max, J_legs, tau_max)

    def _build_rows(self, normals: np.ndarray, mu: Any) -> None:
        """Tangents and the ``facets`` face rows plus the normal row per contact, vectorised."""
        self.mu[...] = face_mu(mu, self.facets, self.inscribed)
        contact_tangents(normals, self.t1, self.t2)
        pyramid_rows(normals, self.mu, self.t1, self.t2, out=self.rows, facets=self.facets)

    def _build_constraints(self, normals, mu, f_min, f_max, J_legs, tau_max) -> None:
        # Pyramid rows change only with the normals or mu: rebuild them only then.
        key = (normals.tobytes(), mu if isinstance(mu, float | int) else np.asarray(mu).tobytes())
        if key != self.key_rows:
            self._build_rows(normals, mu)
            self.key_rows = key
            self.problem.C_revision += 1
        if type(f_min) is float and type(f_max) is float:
            key_b = (f_min, f_max)  # scalars: compare and clip in Python (cheap)
            if key_b != self.key_bounds:
                self.upper_fn[...] = f_max
                self.lower_fn[...] = normal_force_lower_bound(f_min, f_max)
                self.key_bounds = key_b
                self.problem.bounds_revision += 1
        else:
            key_b = (_bound_key(f_min), _bound_key(f_max))
            if key_b != self.key_bounds:
                self.upper_fn[...] = f_max
                np.minimum(f_min, self.upper_fn, out=self.lower_fn)  # normal_force_lower_bound
                self.key_bounds = key_b
                self.problem.bounds_revision += 1
        if self.torque_rows:
            key_J = J_legs.tobytes()
            if key_J != self.key_J:
                np.negative(J_legs.transpose(0, 2, 1), out=self.torque_view)  # tau = -J^T f
                self.key_J = key_J
                self.problem.C_revision += 1
            key_tau = _bound_key(tau_max)
            if key_tau != self.key_tau:
                self.tau_up[...] = tau_max
                np.negative(self.tau_up, out=self.tau_lo)
                self.key_tau = key_tau
                self.problem.bounds_revision += 1

    def build_reference(
        self,
        p: np.ndarray,
        normals: np.ndarray,
        b: np.ndarray,
        mu: Any,
        f_min: Any,
        f_max: Any,
        s_diag: np.ndarray | None,
        S: np.ndarray | None,
        W: np.ndarray | None,
        alpha: float,
        J_legs: np.ndarray | None,
        tau_max: Any,
    ) -> None:
        """The straightforward build (every matrix from scratch), for checking :meth:`build`."""
        self.pe_p[...] = p
        np.matmul(self.L, self.pe, out=self.A_flat)
        if s_diag is not None:
            np.multiply(self.A, s_diag[:, None], out=self.SA)
        else:
            np.matmul(S, self.A, out=self.SA)
        np.matmul(self.A.T, self.SA, out=self.H)
        if W is None:
            self.H_diag += alpha
        else:
            np.multiply(W, alpha, out=self.Wa)
            self.H += self.Wa
        np.matmul(b, self.SA, out=self.g)  # g = -A^T S b
        np.negative(self.g, out=self.g)
        self._build_rows(normals, mu)
        self.upper_fn[...] = f_max
        np.minimum(f_min, self.upper_fn, out=self.lower_fn)  # normal_force_lower_bound
        if self.torque_rows:
            np.negative(J_legs.transpose(0, 2, 1), out=self.torque_view)
            self.tau_up[...] = tau_max
            np.negative(self.tau_up, out=self.tau_lo)
        # Everything may have changed: forget the fast build's keys, upload everything.
        self.key_weights = None
        self.forget_keys()
        self.problem.C_revision += 1
        self.problem.H_revision += 1
        self.problem.bounds_revision += 1

    def safe_default(self, normals: np.ndarray, b: np.ndarray, s_diag, S) -> np.ndarray:
        """Forces along the normals that best balance ``b``, clipped to the normal bounds, (c, 3).

        ``f_i = lambda_i n_i`` with ``lambda = argmin |A N lambda - b|_S`` (least squares over the
        c normal magnitudes), then ``lambda`` clipped to [f_min, f_max]: every force is on its
        cone axis, the safest place for slipping; for the gravity wrench this is the
        gravity-balancing distribution. Non-finite data give ``f_min n``.
        """
        M = np.einsum("kij,ij->ki", self.A.reshape(6, self.c, 3), normals)
        R = np.sqrt(s_diag)[:, None] if s_diag is not None else np.linalg.cholesky(S).T
        try:
            lam = np.linalg.lstsq(R * M if s_diag is not None else R @ M,
                                  (R[:, 0] * b) if s_diag is not None else R @ b,
                                  rcond=None)[0]  # fmt: skip
        except (np.linalg.LinAlgError, ValueError):
            lam = np.full(self.c, np.nan)
        lam = np.where(np.isfinite(lam), lam, self.lower_fn)
        lam = np.clip(lam, self.lower_fn, self.upper_fn)
        return lam[:, None] * normals

    def clamp(self, forces: np.ndarray, normals: np.ndarray) -> np.ndarray:
        """Force each contact's force into its pyramid and normal bounds (a feasible point).

        The normal component is clipped to [f_min, f_max]; for eq. (10) (4 facets) each
        tangential component is clipped to [-mu_face f_n, mu_face f_n], otherwise the tangential
        force is scaled towards the axis until every face row holds. Non-finite forces become
        ``f_min n``.
        """
        f = np.where(np.isfinite(forces), forces, 0.0)
        fn = np.clip(np.einsum("ij,ij->i", f, normals), self.lower_fn, self.upper_fn)
        lim = self.mu * fn
        f1 = np.einsum("ij,ij->i", f, self.t1)
        f2 = np.einsum("ij,ij->i", f, self.t2)
        if self.facets == 4:
            f1 = np.clip(f1, -lim, lim)
            f2 = np.clip(f2, -lim, lim)
        else:
            cos, sin = facet_directions(self.facets)
            reach = (f1[:, None] * cos + f2[:, None] * sin).max(axis=1)  # max_k d_k . f_t > 0
            with np.errstate(divide="ignore", invalid="ignore"):
                scale = np.where(reach > lim, lim / reach, 1.0)
            f1 = f1 * scale
            f2 = f2 * scale
        return fn[:, None] * normals + f1[:, None] * self.t1 + f2[:, None] * self.t2


# -- validation (the stateless API checks everything; the controller only shapes) -------------
def _per_contact(name: str, value: Any, c: int, *, positive: bool, allow_inf: bool) -> Any:
    if isinstance(value, float | int) and not isinstance(value, bool):
        v = float(value)  # fast path: a scalar stays a scalar (the workspace broadcasts it)
        ok = (v > 0 if positive else v >= 0) and (math.isfinite(v) or (allow_inf and v > 0))
        if not ok:
            what = "> 0" if positive else ">= 0"
            fin = "" if allow_inf else " and finite"
            raise ValueError(f"{name} must be {what}{fin}, got {value}")
        return v
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(c, float(arr))
    if arr.shape != (c,):
        raise ValueError(f"{name} must be a scalar or have shape ({c},), got shape {arr.shape}")
    bad = np.isnan(arr) | (np.isinf(arr) if not allow_inf else np.isneginf(arr))
    bad |= arr <= 0 if positive else arr < 0
    if bad.any():
        what = "> 0" if positive else ">= 0"
        fin = "" if allow_inf else " and finite"
        raise ValueError(f"{name} must be {what}{fin} for every contact, got {arr}")
    return arr


def _check_common(
    p_feet_rel_com: Any, normals: Any, wrench_des: Any
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    # The finiteness and unit-norm checks run on Python lists: for a handful of contacts that
    # is several times cheaper than a chain of tiny NumPy reductions.
    p = np.ascontiguousarray(p_feet_rel_com, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 1:
        raise ValueError(f"p_feet_rel_com must have shape (c, 3) with c >= 1, got {p.shape}")
    c = p.shape[0]
    if not math.isfinite(sum(p.ravel().tolist())):
        raise ValueError("p_feet_rel_com must be finite (m, world frame, foot minus CoM)")
    n = np.ascontiguousarray(normals, dtype=float)
    if n.shape != (c, 3):
        raise ValueError(f"normals must have shape ({c}, 3) like p_feet_rel_com, got {n.shape}")
    for x, y, z in n.tolist():
        if not abs(x * x + y * y + z * z - 1.0) <= 2 * NORMAL_TOL:  # |n|^2 - 1 ~ 2 (|n| - 1)
            raise ValueError(
                "normals must be unit vectors (|n| = 1 within 1e-6), got norms "
                f"{np.sqrt((n * n).sum(axis=1))}"
            )
    b = np.ascontiguousarray(wrench_des, dtype=float)
    if b.shape != (6,) or not math.isfinite(sum(b.tolist())):
        raise ValueError(f"wrench_des must be a finite (6,) vector (force N, moment Nm), got {b}")
    return p, n, b


def _check_S(S: Any) -> tuple[np.ndarray | None, np.ndarray | None]:
    if S is None:
        return DEFAULT_S, None
    S = np.asarray(S, dtype=float)
    if S.shape == (6,):
        if not np.all(np.isfinite(S) & (S > 0)):
            raise ValueError(f"S must have positive finite diagonal entries, got {S}")
        return S, None
    if S.shape == (6, 6):
        if np.allclose(S, np.diag(np.diag(S)), rtol=0, atol=0):
            return _check_S(np.diag(S).copy())
        if not np.allclose(S, S.T) or np.any(np.linalg.eigvalsh(S) <= 0):
            raise ValueError("S must be symmetric positive definite (6 x 6)")
        return None, np.ascontiguousarray(S)
    raise ValueError(f"S must be a (6,) diagonal or a (6, 6) matrix, got shape {S.shape}")


def _check_W(W: Any, c: int) -> np.ndarray | None:
    if W is None:
        return None
    W = np.ascontiguousarray(W, dtype=float)
    if W.shape != (3 * c, 3 * c):
        raise ValueError(f"W must have shape {(3 * c, 3 * c)} (3c x 3c), got {W.shape}")
    if not np.all(np.isfinite(W)) or not np.allclose(W, W.T, rtol=1e-10, atol=1e-12):
        raise ValueError("W must be finite and symmetric")
    try:
        np.linalg.cholesky(W)
    except np.linalg.LinAlgError:
        raise ValueError("W must be positive definite") from None
    return W


def _check_torque(J_legs: Any, tau_max: Any, c: int) -> tuple[np.ndarray | None, Any]:
    if J_legs is None and tau_max is None:
        return None, None
    if J_legs is None or tau_max is None:
        raise ValueError("J_legs and tau_max must be given together (torque-limit rows)")
    J = np.ascontiguousarray(J_legs, dtype=float)
    if J.shape != (c, 3, 3) or not np.all(np.isfinite(J)):
        raise ValueError(f"J_legs must be a finite ({c}, 3, 3) array, got shape {J.shape}")
    tau = np.asarray(tau_max, dtype=float)
    try:
        tau = np.broadcast_to(tau, (c, 3)).copy()
    except ValueError:
        raise ValueError(
            f"tau_max must be a scalar, (3,) or ({c}, 3) array, Nm, got shape {tau.shape}"
        ) from None
    if not np.all(tau > 0) or np.isnan(tau).any():
        raise ValueError(f"tau_max must be > 0, Nm, got {tau_max}")
    return J, tau


# -- the controller's QP ------------------------------------------------------------------------
class GrfQp:
    """The GRF QP solved every control cycle: preallocated, vectorised, warm-started, safe.

    Buffers are allocated once per (contact count, torque rows) and rewritten in place. DAQP is
    warm-started from the previous cycle's solution of the same size. A solver failure (or
    exception) never propagates: the result is the last good solution of the same stance
    (clamped into the current bounds) or the safe default, with status ``fallback``.

    Args:
        S: wrench weights, (6,) diagonal or (6, 6), default Table 1's diag(5, 5, 10, 10, 10, 10).
        alpha: weight of the regulariser, > 0 (Table 1: 0.01).
        solver: ``"daqp"``, ``"quadprog"`` or a :class:`QpSolver` instance.
        warm_start: warm-start the solver from the previous solution of the same size.
        wrench_rtol: relative S-weighted residual above which a solution is ``best_effort``.
        wrench_atol: absolute S-weighted residual allowance.
        facets: keyword-only, faces ``N >= 3`` of each friction pyramid (friction.py); 4 is
            eq. (10). Each contact has ``N + 1`` rows, built vectorised only when the normals or
            ``mu`` change.
        inscribed: keyword-only. ``False`` (the paper's convention): faces at ``mu``, touching
            the cone, edges allowing ``|f_t| / f_n = mu / cos(pi / N)`` (``sqrt(2) mu`` for
            eq. 10). ``True``: faces at ``mu cos(pi / N)``, edges on the cone, so every force
            returned satisfies ``|f_t| <= mu f_n``.

    Attributes:
        n_solves: number of :meth:`solve` calls.
        n_best_effort: results flagged ``best_effort``.
        n_fallback: results flagged ``fallback``.
        last_message: solver text of the last fallback.
    """

    def __init__(
        self,
        S: Any = None,
        alpha: float = DEFAULT_ALPHA,
        solver: str | QpSolver = "daqp",
        warm_start: bool = True,
        wrench_rtol: float = WRENCH_RTOL,
        wrench_atol: float = WRENCH_ATOL,
        *,
        facets: int = DEFAULT_FACETS,
        inscribed: bool = False,
    ) -> None:
        self.facets = check_facets(facets)
        self.inscribed = bool(inscribed)
        self._s_diag, self._S = _check_S(S)
        if not (np.isfinite(alpha) and alpha > 0):
            raise ValueError(f"alpha must be a finite number > 0, got {alpha}")
        self.alpha = float(alpha)
        self.solver = make_solver(solver) if isinstance(solver, str) else solver
        self.warm_start = warm_start
        self.wrench_rtol = float(wrench_rtol)
        self.wrench_atol = float(wrench_atol)
        self._workspaces: dict[tuple[int, bool], _Workspace] = {}
        self._last_good: dict[Hashable, np.ndarray] = {}
        self.n_solves = 0
        self.n_best_effort = 0
        self.n_fallback = 0
        self.last_message = ""
        self._reference_build = False  # tests: build every matrix from scratch, upload all

    def reset(self) -> None:
        """Forget warm starts, last good solutions and counters."""
        self._workspaces.clear()
        self._last_good.clear()
        self.n_solves = self.n_best_effort = self.n_fallback = 0

    def workspace(self, c: int, torque_rows: bool) -> _Workspace:
        """The preallocated buffers for ``c`` contacts (created on first use)."""
        ws = self._workspaces.get((c, torque_rows))
        if ws is None:
            ws = _Workspace(c, torque_rows, self.facets, self.inscribed)
            self._workspaces[(c, torque_rows)] = ws
        return ws

    def solve(
        self,
        p_feet_rel_com: np.ndarray,
        normals: np.ndarray,
        wrench_des: np.ndarray,
        mu: Any,
        f_min: Any,
        f_max: Any,
        W: np.ndarray | None = None,
        J_legs: np.ndarray | None = None,
        tau_max: Any = None,
        stance: Hashable | None = None,
    ) -> GrfResult:
        """Solve this cycle's QP. Never raises for arrays of the documented shapes.

        Args:
            p_feet_rel_com: (c, 3) foot minus CoM, m, world frame (C-contiguous float array).
            normals: (c, 3) unit contact normals, world frame.
            wrench_des: (6,) desired wrench ``b``: force N, then moment about the CoM Nm, world.
            mu: friction coefficients, scalar or (c,).
            f_min: lower normal-force bounds, N, scalar or (c,); clipped to ``f_max``.
            f_max: upper normal-force bounds, N, scalar or (c,); 0 unloads a foot completely.
            W: optional (3c, 3c) regulariser weight (default identity).
            J_legs: optional (c, 3, 3) leg Jacobians (joint rates to foot velocity, world axes);
                with ``tau_max`` adds the rows ``-tau_max <= -J_i^T f_i <= tau_max``.
            tau_max: joint torque limits, Nm, scalar, (3,) or (c, 3).
            stance: key of the stance for the fallback's last good solution (default: c).

        Returns:
            The :class:`GrfResult`.

        Raises:
            ValueError: only for arrays of the wrong shape (a programming error).
        """
        t0 = time.perf_counter_ns()
        c = p_feet_rel_com.shape[0]
        if p_feet_rel_com.shape != (c, 3) or normals.shape != (c, 3) or wrench_des.shape != (6,):
            raise ValueError(
                f"p_feet_rel_com and normals must be (c, 3) and wrench_des (6,); got "
                f"{p_feet_rel_com.shape}, {normals.shape}, {wrench_des.shape}"
            )
        torque = J_legs is not None
        if torque and (J_legs.shape != (c, 3, 3) or tau_max is None):
            raise ValueError(f"J_legs must be ({c}, 3, 3) and comes with tau_max")
        if W is not None and W.shape != (3 * c, 3 * c):
            raise ValueError(f"W must be ({3 * c}, {3 * c}), got {W.shape}")
        self.n_solves += 1
        ws = self._workspaces.get((c, torque)) or self.workspace(c, torque)
        key = c if stance is None else stance
        return self._run(
            ws, p_feet_rel_com, normals, wrench_des, mu, f_min, f_max, self._s_diag, self._S, W,
            self.alpha, J_legs, tau_max, key, self.warm_start, t0,
        )  # fmt: skip

    def _run(self, ws, p, normals, b, mu, f_min, f_max, s_diag, S, W, alpha, J, tau, key, warm,
             t0) -> GrfResult:  # fmt: skip
        sol: QpSolution | None = None
        message = ""
        try:
            if self._reference_build:
                ws.build_reference(p, normals, b, mu, f_min, f_max, s_diag, S, W, alpha, J, tau)
            else:
                ws.build(p, normals, b, mu, f_min, f_max, s_diag, S, W, alpha, J, tau)
            sol = self.solver.solve(ws.problem, ws.last_solution if warm else None)
        except Exception as exc:  # noqa: BLE001 - the control loop must never see an exception
            message = f"{type(exc).__name__}: {exc}"
        return self._finish(ws, sol, message, normals, b, s_diag, S, key, t0)

    def solve_built(self, ws: _Workspace, normals: np.ndarray, b: np.ndarray, key: Hashable,
                    t0: int) -> GrfResult:  # fmt: skip
        """Solve a problem whose H, g, C and bounds the caller wrote into ``ws`` itself.

        For a caller that builds this cycle's QP in its own compiled kernel (the whole-body
        controller's fast path): it must have bumped the problem's revision counters for what it
        rewrote and reset the workspace's keys (:meth:`_Workspace.forget_keys`). Failure handling
        and the status are those of :meth:`solve`.

        Args:
            ws: the workspace, from :meth:`workspace`.
            normals: (c, 3) the unit normals the pyramid rows were built from (for a fallback).
            b: (6,) desired wrench, as in :meth:`solve`.
            key: stance key of the fallback's last good solution.
            t0: ``time.perf_counter_ns()`` at the start of the caller's build.
        """
        self.n_solves += 1
        sol: QpSolution | None = None
        message = ""
        try:
            sol = self.solver.solve(ws.problem, ws.last_solution if self.warm_start else None)
        except Exception as exc:  # noqa: BLE001 - the control loop must never see an exception
            message = f"{type(exc).__name__}: {exc}"
        return self._finish(ws, sol, message, normals, b, self._s_diag, self._S, key, t0)

    def _finish(self, ws, sol, message, normals, b, s_diag, S, key, t0) -> GrfResult:
        """Status, fallback, residual and counters of a solve (see the module docstring)."""
        if sol is not None and sol.found:
            ws.last_solution = sol
            x = sol.x
            status = GrfStatus.OPTIMAL
        else:
            message = sol.status if sol is not None else message
            ws.last_solution = None
            try:
                last = self._last_good.get(key) if key is not None else None
                if last is not None and last.shape == (ws.c, 3):
                    forces = ws.clamp(last, normals)
                else:
                    forces = ws.safe_default(normals, b, s_diag, S)
                x = forces.reshape(-1)
            except Exception:  # noqa: BLE001
                x = np.zeros(ws.n)
            status = GrfStatus.FALLBACK
            self.n_fallback += 1
            self.last_message = message
        forces = x.reshape(ws.c, 3)
        if s_diag is not None:
            wrench, residual = np.empty(6), np.empty(6)
            r2 = _residual_kernel(ws.A, x, b, s_diag, wrench, residual)
        else:
            wrench = ws.A.dot(x)
            residual = wrench - b
            r2 = residual @ S @ residual
        r_norm = r2**0.5
        if status is GrfStatus.OPTIMAL:
            # |b|_S is needed only when the residual exceeds the absolute allowance.
            rtol, atol = self.wrench_rtol, self.wrench_atol
            if not (rtol >= 0.0 and r_norm <= atol):
                b2 = np.dot(b * s_diag, b) if s_diag is not None else b @ S @ b
                if r_norm > rtol * b2**0.5 + atol:
                    status = GrfStatus.BEST_EFFORT
                    self.n_best_effort += 1
            if key is not None:
                self._last_good[key] = forces
        iters = sol.iterations if sol is not None else 0
        t_solve = sol.solve_time_s if sol is not None else 0.0
        total = (time.perf_counter_ns() - t0) * 1e-9
        return GrfResult(
            forces, status, wrench, residual, r_norm, iters, t_solve, total, self.solver.name,
            message,
        )  # fmt: skip


# -- the stateless public contract ------------------------------------------------------------
_local = threading.local()


def _stateless(solver: str, facets: int, inscribed: bool) -> GrfQp:
    """A per-thread GrfQp per (solver, pyramid) used only for its buffers (no warm start)."""
    cache = getattr(_local, "qps", None)
    if cache is None:
        cache = _local.qps = {}
    key = (solver, facets, inscribed)
    qp = cache.get(key)
    if qp is None:
        qp = cache[key] = GrfQp(solver=solver, warm_start=False, facets=facets, inscribed=inscribed)
    return qp


def solve_grf(
    p_feet_rel_com: Any,
    normals: Any,
    wrench_des: Any,
    mu: Any,
    f_min: Any,
    f_max: Any,
    S: Any = None,
    W: Any = None,
    alpha: float = DEFAULT_ALPHA,
    *,
    J_legs: Any = None,
    tau_max: Any = None,
    solver: str = "daqp",
    wrench_rtol: float = WRENCH_RTOL,
    wrench_atol: float = WRENCH_ATOL,
    facets: int = DEFAULT_FACETS,
    inscribed: bool = False,
) -> GrfResult:
    """Solve the GRF QP of eq. (7)-(10) once, with every argument validated.

    The result depends only on the arguments (no warm start, no history); a solver failure gives
    the safe default with status ``fallback`` (see the module docstring).

    Args:
        p_feet_rel_com: (c, 3) foot positions minus the CoM, m, world frame, c >= 1.
        normals: (c, 3) unit contact normals, world frame.
        wrench_des: (6,) desired wrench ``b`` of eq. (7): force (N) then moment about the CoM
            (Nm), world frame, e.g. ``(m (xdd_des + [0, 0, 9.81]), I_G wd_des)``.
        mu: friction coefficients, > 0, scalar or (c,).
        f_min: lower bounds on the normal forces, N, >= 0, scalar or (c,).
        f_max: upper bounds on the normal forces, N, >= f_min (inf allowed), scalar or (c,).
        S: wrench weights of eq. (8), (6,) diagonal or (6, 6) SPD; default
            diag(5, 5, 10, 10, 10, 10).
        W: (3c, 3c) SPD regulariser weight; default identity (see ``regularisers.py``).
        alpha: weight of the regulariser, > 0.
        J_legs: optional (c, 3, 3) leg Jacobians (joint rates to foot velocity, world axes) for
            hard joint-torque limits ``|J_i^T f_i| <= tau_max`` (eq. 11 torques).
        tau_max: joint torque limits, Nm, > 0, scalar, (3,) per joint or (c, 3).
        solver: ``"daqp"`` or ``"quadprog"``.
        wrench_rtol: relative S-weighted residual above which the result is ``best_effort``.
        wrench_atol: absolute S-weighted residual allowance.
        facets: faces ``N >= 3`` of each friction pyramid (friction.py); 4 (default) is eq. (10)
            exactly.
        inscribed: ``False`` (default, the paper's convention): faces at ``mu``, touching the
            cone; the edges allow ``|f_t| / f_n`` up to ``mu / cos(pi / N)`` (``sqrt(2) mu`` for
            eq. 10). ``True``: faces at ``mu cos(pi / N)``, edges on the cone, so every returned
            force has ``|f_t| <= mu f_n`` (at the price of excluding forces in the cone beyond
            ``mu cos(pi / N)`` between the edges).

    Returns:
        :class:`GrfResult` with ``.forces`` (c, 3), N, and ``.status``.

    Raises:
        ValueError: naming the argument when a shape or value is invalid.
    """
    t0 = time.perf_counter_ns()
    p, n, b = _check_common(p_feet_rel_com, normals, wrench_des)
    c = p.shape[0]
    mu_a = _per_contact("mu", mu, c, positive=True, allow_inf=False)
    fmin_a = _per_contact("f_min", f_min, c, positive=False, allow_inf=False)
    fmax_a = _per_contact("f_max", f_max, c, positive=False, allow_inf=True)
    scalars = type(fmin_a) is float and type(fmax_a) is float
    if (fmin_a > fmax_a) if scalars else np.any(np.greater(fmin_a, fmax_a)):
        raise ValueError(f"f_min must not exceed f_max for any contact: {fmin_a} > {fmax_a}")
    s_diag, S_full = _check_S(S)
    W_a = _check_W(W, c)
    if not (math.isfinite(alpha) if type(alpha) is float else np.isfinite(alpha)) or alpha <= 0:
        raise ValueError(
            f"alpha must be a finite number > 0 (H must be positive definite), got {alpha}"
        )
    J, tau = _check_torque(J_legs, tau_max, c)
    if solver not in ("daqp", "quadprog"):
        raise ValueError(f"solver={solver!r} is unknown; valid solvers are daqp, quadprog")
    facets = check_facets(facets)
    qp = _stateless(solver, facets, bool(inscribed))
    qp.wrench_rtol, qp.wrench_atol = float(wrench_rtol), float(wrench_atol)
    ws = qp.workspace(c, J is not None)
    return qp._run(
        ws, p, n, b, mu_a, fmin_a, fmax_a, s_diag, S_full, W_a, float(alpha), J, tau, None,
        False, t0,
    )  # fmt: skip


__all__ = [
    "DEFAULT_ALPHA",
    "DEFAULT_S",
    "GrfQp",
    "GrfResult",
    "GrfStatus",
    "solve_grf",
]
