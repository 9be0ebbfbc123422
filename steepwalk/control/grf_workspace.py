"""The GRF QP's data for ``c`` contacts: preallocated buffers, the per-cycle build, the fallback.

:class:`GrfWorkspace` holds the problem of :mod:`steepwalk.control.grf_qp` in the solvers' form
(:class:`~steepwalk.control.qp_solvers.QpProblem`)::

    minimise    0.5 f^T H f + g^T f
    subject to  lower <= C f <= upper

with, for the stacked forces ``f`` (3c,), world frame, N, and the desired wrench ``b`` (6,)::

    H = A^T S A + alpha W        g = -A^T S b                 (eq. 8, the factor 2 cancels)
    A = [I ... I; [p_1 x] ... [p_c x]]                        (eq. 7, p_i foot minus CoM, m)
    C = [pyramid rows of each contact; -J_i^T blocks]         (eq. 10; optional torque rows)

The build is incremental: every array is rewritten in place, and only when its inputs changed
(compared to the bit), and the problem's revision counters tell a persistent solver what to
upload again. This is the only place where those matrices are built; the friction pyramid's rows
come from :func:`steepwalk.control.friction.pyramid_rows`, the one function that builds them.

Units: forces N, positions m, moments Nm, torques Nm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from steepwalk.control.friction import (
    DEFAULT_FACETS,
    block_diagonal_view,
    contact_tangents,
    face_mu,
    facet_directions,
    pyramid_bounds,
    pyramid_rows,
)
from steepwalk.control.qp_solvers import QpProblem, QpSolution


@njit(cache=True, inline="always")
def normal_force_lower_bound(f_min: float, f_max: float) -> float:
    """Lower bound of a contact's normal force: ``f_min`` clipped to its ``f_max``.

    While a foot is unloaded or loaded its ``f_max`` is splined through 0 (section 3), below the
    constant ``f_min`` of eq. (8): the bounds then become ``[f_max, f_max]``. A NaN ``f_max``
    stays NaN (as ``np.minimum``, the array form used where whole rows are set at once).
    """
    return f_max if (f_max < f_min or f_max != f_max) else f_min


@dataclass(frozen=True, slots=True, eq=False)
class WrenchWeights:
    """The weights of the cost of eq. (8), ``(A f - b)^T S (A f - b) + alpha f^T W f``.

    Attributes:
        s_diag: (6,) diagonal of ``S`` (force rows, then moment rows), or None when ``S`` is full.
        S: (6, 6) symmetric positive-definite ``S`` when it is not diagonal, else None.
        alpha: weight of the regulariser, > 0.
        key: equality key of the three (compared when a workspace is given other weights).
    """

    s_diag: np.ndarray | None
    S: np.ndarray | None
    alpha: float
    key: tuple = field(init=False, repr=False)

    def __post_init__(self) -> None:
        matrix = self.s_diag if self.s_diag is not None else self.S
        object.__setattr__(self, "key", (matrix.tobytes(), self.s_diag is None, self.alpha))

    def cholesky_factor(self) -> np.ndarray:
        """``R`` with ``S = R^T R`` (6, 6): ``diag(sqrt(s))`` for a diagonal ``S``."""
        if self.s_diag is not None:
            return np.diag(np.sqrt(self.s_diag))
        return np.linalg.cholesky(self.S).T

    def norm2(self, v: np.ndarray) -> float:
        """``v^T S v`` of a wrench-sized vector (6,)."""
        if self.s_diag is not None:
            return float(np.dot(v * self.s_diag, v))
        return float(v @ self.S @ v)


# -- compiled kernels of the per-cycle build and diagnostics ----------------------------------
@njit(cache=True)
def _build_kernel(p, NS_R, B, W, alpha, Hg, b) -> None:
    """``A``, ``-S A``, ``R A``, ``H`` and ``g`` of one cycle in one compiled call.

    ``A`` of eq. (7) from the foot positions ``p`` (c, 3) (identity blocks, then ``[p_i x]``),
    ``-S A = NS @ A`` and ``R A = Rw @ A`` (``NS_R = [-S; R]`` (12, 6), zero entries skipped),
    all into the top 18 rows of ``B``; then ``H = B[12:]^T B[12:]`` (``A^T S A + alpha I``, the
    rows below 18 being ``sqrt(alpha) I``) or, with a ``W``, ``H = (R A)^T (R A) + alpha W``;
    last ``g = b @ (-S A)``; ``Hg = [H; g]`` (n + 1, n).
    """
    n = Hg.shape[1]
    NS, Rw, H, g = NS_R[:6], NS_R[6:], Hg[:n], Hg[n]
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


class TorqueBounds(NamedTuple):
    """Per-joint bounds of the torque rows ``lower <= -J_i^T f_i <= upper``, Nm, (c, 3) each.

    :meth:`around` makes the rows bound the whole feedforward torque of eq. (11) with the legs'
    own gravity torques, ``|g_i - J_i^T f_i| <= tau_max``, instead of ``|J_i^T f_i|`` alone.
    """

    lower: np.ndarray
    upper: np.ndarray

    @classmethod
    def around(cls, tau_max: Any, g_legs: np.ndarray) -> TorqueBounds:
        """The bounds of ``-tau_max <= g_legs - J_i^T f_i <= tau_max``.

        Args:
            tau_max: joint torque limits, Nm, > 0, scalar, (3,) or (c, 3).
            g_legs: (c, 3) the stance legs' own gravity torques (eq. 11's added term), Nm.
        """
        return cls(-tau_max - g_legs, tau_max - g_legs)


def _bound_key(value: Any) -> Any:
    """A cheap equality key of a scalar or per-contact bound (the value, or dtype and bytes)."""
    if type(value) is float or type(value) is int:
        return value
    arr = value if type(value) is np.ndarray else np.asarray(value)
    return (arr.dtype.char, arr.shape, arr.tobytes())


class GrfWorkspace:
    """Buffers and views of the QP for ``c`` contacts, built once, rewritten per cycle.

    With ``S = R^T R`` (``R = diag(sqrt(s))`` for a diagonal ``S``), ``A``, ``-S A`` and ``R A``
    are written into the top 18 rows of ``B``; below them sit the constant rows
    ``sqrt(alpha) I``, so ``H = A^T S A + alpha I = B[12:]^T B[12:]`` and
    ``g = -A^T S b = b @ (-S A)``. ``H`` is rebuilt (and uploaded to the solver, which refactors
    it) only when the foot positions or ``W`` changed; the pyramid rows, normal bounds and torque
    rows only when their inputs changed.

    The pyramid has ``facets + 1`` rows per contact (friction.py; 5 for eq. 10); with
    ``inscribed`` its faces are at ``mu cos(pi / facets)`` (``mu`` holds that ``mu_face``).

    Args:
        c: number of contacts, >= 1.
        torque_rows: add the ``3 c`` rows ``-tau_max <= -J_i^T f_i <= tau_max``.
        facets: faces of each friction pyramid, >= 3 (4 is eq. 10).
        inscribed: edges (rather than faces) on the friction cone.

    Attributes:
        c, n, m: contacts, variables ``3 c`` and constraint rows.
        A: (6, n) the ``A`` of eq. (7) of the last build (a view of ``B``).
        H, g, C, lower, upper: the solver's data (the arrays of :attr:`problem`).
        lower_fn, upper_fn: (c,) views of the normal-force rows' bounds, N.
        mu: (c,) the face friction coefficient of each contact's rows.
        t1, t2: (c, 3) the contact tangents of the pyramid rows, world frame.
        problem: the :class:`QpProblem` over these arrays, with its revision counters.
        last_solution: the solver's last good solution (its warm start), or None.
        wrench, residual: (6,) ``A x`` and ``A x - b`` of the last :meth:`wrench_residual`.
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
        # B = [A; -S A; R A; sqrt(alpha) I], (18 + n, n); see the class docstring.
        self.B = np.zeros((18 + n, n))
        self.A = self.B[:6]
        self.NSA = self.B[6:12]  # -S A
        self.NS_R = np.empty((12, 6))  # [-S; R], S = R^T R
        self.NS, self.Rw = self.NS_R[:6], self.NS_R[6:]
        self.weights: WrenchWeights | None = None
        self.key_weights: tuple | None = None
        self.key_p: bytes | None = None
        self.key_W: bytes | None = None
        self.key_J: bytes | None = None
        self.key_tau: Any = None
        self.Hg = np.empty((n + 1, n))  # [H; g], one argument of the compiled build
        self.H, self.g = self.Hg[:n], self.Hg[n]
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
        self.wrench = np.empty(6)  # A x and A x - b of the last solve (wrench_residual)
        self.residual = np.empty(6)

    def use_weights(self, weights: WrenchWeights) -> None:
        """Set ``-S``, ``R`` and the ``sqrt(alpha) I`` rows of ``B`` if the weights changed."""
        self.weights = weights
        if weights.key == self.key_weights:
            return
        n = self.n
        S_mat = np.diag(weights.s_diag) if weights.s_diag is not None else weights.S
        np.negative(S_mat, out=self.NS)
        self.Rw[...] = weights.cholesky_factor()
        self.B[18:] = math.sqrt(weights.alpha) * np.eye(n)
        self.key_weights = weights.key
        self.key_p = None  # H must be rebuilt

    def build(
        self,
        weights: WrenchWeights,
        p: np.ndarray,
        normals: np.ndarray,
        b: np.ndarray,
        mu: Any,
        f_min: Any,
        f_max: Any,
        W: np.ndarray | None,
        J_legs: np.ndarray | None,
        tau_max: Any,
    ) -> None:
        """Write H, g, C, lower, upper of this cycle's QP in place (no large allocation).

        Only what changed is rewritten, and the problem's revision counters say what was.

        Args:
            weights: ``S`` and ``alpha``.
            p: (c, 3) foot minus CoM, m, world frame (C-contiguous).
            normals: (c, 3) unit contact normals, world frame.
            b: (6,) desired wrench: force N, then moment about the CoM Nm, world frame.
            mu: friction coefficients, scalar or (c,).
            f_min: lower normal-force bounds, N, scalar or (c,); clipped to ``f_max``.
            f_max: upper normal-force bounds, N, scalar or (c,).
            W: (3c, 3c) regulariser weight, or None for the identity.
            J_legs: (c, 3, 3) leg Jacobians (world axes) of the torque rows, or None.
            tau_max: the torque rows' limits, Nm, scalar, (3,) or (c, 3) (``+-tau_max``), or a
                :class:`TorqueBounds`.
        """
        if weights is not self.weights:
            self.use_weights(weights)
        key_p = p.tobytes()
        key_W = W.tobytes() if W is not None else None
        if key_p != self.key_p or key_W != self.key_W:
            # A, -S A, R A, H and g = -A^T S b, compiled.
            _build_kernel(p, self.NS_R, self.B, W, weights.alpha, self.Hg, b)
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
            key_b = (
                f_min if type(f_min) is float else _bound_key(f_min),
                (f_max.dtype.char, f_max.tobytes())
                if type(f_max) is np.ndarray
                else _bound_key(f_max),
            )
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
            if type(tau_max) is TorqueBounds:  # changes with the posture: every cycle
                self.tau_lo[...] = tau_max.lower
                self.tau_up[...] = tau_max.upper
                self.key_tau = None
                self.problem.bounds_revision += 1
                return
            key_tau = _bound_key(tau_max)
            if key_tau != self.key_tau:
                self.tau_up[...] = tau_max
                np.negative(self.tau_up, out=self.tau_lo)
                self.key_tau = key_tau
                self.problem.bounds_revision += 1

    def wrench_residual(
        self, x: np.ndarray, b: np.ndarray, weights: WrenchWeights
    ) -> tuple[np.ndarray, np.ndarray, float]:
        """``(A x, A x - b, |A x - b|_S)`` for the forces ``x`` (3c,): N and Nm, world frame.

        The two vectors are the workspace's :attr:`wrench` and :attr:`residual` (no allocation
        per cycle): the next call overwrites them.
        """
        wrench, residual = self.wrench, self.residual
        if weights.s_diag is not None:
            r2 = _residual_kernel(self.A, x, b, weights.s_diag, wrench, residual)
        else:
            np.dot(self.A, x, out=wrench)
            np.subtract(wrench, b, out=residual)
            r2 = residual @ weights.S @ residual
        return wrench, residual, r2**0.5

    def safe_default(
        self, normals: np.ndarray, b: np.ndarray, weights: WrenchWeights
    ) -> np.ndarray:
        """Forces along the normals that best balance ``b``, clipped to the normal bounds, (c, 3).

        ``f_i = lambda_i n_i`` with ``lambda = argmin |A N lambda - b|_S`` (least squares over the
        c normal magnitudes), then ``lambda`` clipped to [f_min, f_max]: every force is on its
        cone axis, the safest place for slipping; for the gravity wrench this is the
        gravity-balancing distribution. Non-finite data give ``f_min n``.
        """
        M = np.einsum("kij,ij->ki", self.A.reshape(6, self.c, 3), normals)
        s_diag = weights.s_diag
        R = np.sqrt(s_diag)[:, None] if s_diag is not None else np.linalg.cholesky(weights.S).T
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


__all__ = ["GrfWorkspace", "TorqueBounds", "WrenchWeights", "normal_force_lower_bound"]
