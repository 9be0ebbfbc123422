"""The ground-reaction-force QP of eq. (7)-(10), stateless and as a warm-started controller.

Problem (eq. 8), for ``c >= 1`` stance feet (Remark 2) with stacked forces ``f`` (3c,), world
frame, N, the force of the ground on the robot::

    minimise    (A f - b)^T S (A f - b) + alpha f^T W f
    subject to  the friction pyramid and normal bounds of eq. (10)  (friction.py)
                optionally  -tau_max <= -J_leg,i^T f_i <= tau_max   (hard joint-torque limits)
                or          -tau_max <= g_i - J_leg,i^T f_i <= tau_max  (with the legs' gravity)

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

The problem's data (``H``, ``g``, the pyramid and torque rows, their bounds) are built, in place
and only where their inputs changed, by :class:`~steepwalk.control.grf_workspace.GrfWorkspace`;
this module owns the contract: validation, solving, the status and the fallback.

Units: forces N, positions m, moments Nm, torques Nm, times s.
"""

from __future__ import annotations

import enum
import math
import threading
import time
from collections.abc import Callable, Hashable
from dataclasses import dataclass
from typing import Any

import numpy as np

from steepwalk.control.friction import DEFAULT_FACETS, check_facets
from steepwalk.control.grf_workspace import (
    GrfWorkspace,
    TorqueBounds,
    WrenchWeights,
    normal_force_lower_bound,
)
from steepwalk.control.qp_solvers import QpSolution, QpSolver, make_solver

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


@dataclass(slots=True)
class GrfResult:
    """The forces and diagnostics of one GRF solve.

    From :meth:`GrfQp.solve` (the control loop's), ``wrench`` and ``residual`` are the
    workspace's buffers, overwritten by the next solve with the same contact count (copy them
    to keep them); ``forces`` is the solver's own array. :func:`solve_grf` returns copies.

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
GrfBuild = Callable[..., None]
"""Writes one cycle's QP data into a workspace: ``build(ws, weights, p, normals, b, mu, f_min,
f_max, W, J_legs, tau_max)`` with the arguments of :meth:`GrfWorkspace.build` (its default)."""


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
        build: keyword-only, how each cycle's QP data are written into the workspace (a
            :data:`GrfBuild`); default the incremental compiled :meth:`GrfWorkspace.build`.
            The tests inject a from-scratch reference build here.

    Attributes:
        weights: the :class:`WrenchWeights` (``S`` and ``alpha``) of every solve.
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
        build: GrfBuild | None = None,
    ) -> None:
        self.facets = check_facets(facets)
        self.inscribed = bool(inscribed)
        s_diag, S_full = _check_S(S)
        if not (np.isfinite(alpha) and alpha > 0):
            raise ValueError(f"alpha must be a finite number > 0, got {alpha}")
        self.weights = WrenchWeights(s_diag, S_full, float(alpha))
        self.solver = make_solver(solver) if isinstance(solver, str) else solver
        self.warm_start = warm_start
        self.wrench_rtol = float(wrench_rtol)
        self.wrench_atol = float(wrench_atol)
        self._build = build if build is not None else GrfWorkspace.build
        self._workspaces: dict[tuple[int, bool], GrfWorkspace] = {}
        self._last_good: dict[Hashable, np.ndarray] = {}
        self.n_solves = 0
        self.n_best_effort = 0
        self.n_fallback = 0
        self.last_message = ""

    @property
    def alpha(self) -> float:
        """Weight of the regulariser (``weights.alpha``)."""
        return self.weights.alpha

    def reset(self) -> None:
        """Forget warm starts, last good solutions and counters."""
        self._workspaces.clear()
        self._last_good.clear()
        self.n_solves = self.n_best_effort = self.n_fallback = 0

    def workspace(self, c: int, torque_rows: bool) -> GrfWorkspace:
        """The preallocated buffers for ``c`` contacts (created on first use)."""
        ws = self._workspaces.get((c, torque_rows))
        if ws is None:
            ws = GrfWorkspace(c, torque_rows, self.facets, self.inscribed)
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
            tau_max: joint torque limits, Nm, scalar, (3,) or (c, 3), or the rows' own
                :class:`~steepwalk.control.grf_workspace.TorqueBounds` (e.g. around the legs'
                gravity torques).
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
            ws, self.weights, p_feet_rel_com, normals, wrench_des, mu, f_min, f_max, W, J_legs,
            tau_max, key, self.warm_start, t0,
        )  # fmt: skip

    def _run(self, ws, weights, p, normals, b, mu, f_min, f_max, W, J, tau, key, warm,
             t0) -> GrfResult:  # fmt: skip
        """Build (``self._build``), solve, then :meth:`_finish`; never raises."""
        sol: QpSolution | None = None
        message = ""
        try:
            self._build(ws, weights, p, normals, b, mu, f_min, f_max, W, J, tau)
            sol = self.solver.solve(ws.problem, ws.last_solution if warm else None)
        except Exception as exc:  # noqa: BLE001 - the control loop must never see an exception
            message = f"{type(exc).__name__}: {exc}"
        return self._finish(ws, weights, sol, message, normals, b, key, t0)

    def _finish(self, ws, weights, sol, message, normals, b, key, t0) -> GrfResult:
        """Status, fallback, residual and counters of a solve (see the module docstring)."""
        if sol is not None and sol.found:  # the common case first, with no other branch
            ws.last_solution = sol
            x = sol.x
            forces = x.reshape(ws.c, 3)
            wrench, residual, r_norm = ws.wrench_residual(x, b, weights)
            status = GrfStatus.OPTIMAL
            # |b|_S is needed only when the residual exceeds the absolute allowance.
            rtol, atol = self.wrench_rtol, self.wrench_atol
            if not (rtol >= 0.0 and r_norm <= atol):
                if r_norm > rtol * weights.norm2(b) ** 0.5 + atol:
                    status = GrfStatus.BEST_EFFORT
                    self.n_best_effort += 1
            if key is not None:
                self._last_good[key] = forces
            return GrfResult(
                forces, status, wrench, residual, r_norm, sol.iterations, sol.solve_time_s,
                (time.perf_counter_ns() - t0) * 1e-9, self.solver.name, message,
            )  # fmt: skip
        return self._fallback(ws, weights, sol, message, normals, b, key, t0)

    def _fallback(self, ws, weights, sol, message, normals, b, key, t0) -> GrfResult:
        """The result of a failed solve: the last good forces of the stance, or the default."""
        message = sol.status if sol is not None else message
        ws.last_solution = None
        try:
            last = self._last_good.get(key) if key is not None else None
            if last is not None and last.shape == (ws.c, 3):
                forces = ws.clamp(last, normals)
            else:
                forces = ws.safe_default(normals, b, weights)
            x = forces.reshape(-1)
        except Exception:  # noqa: BLE001
            x = np.zeros(ws.n)
        self.n_fallback += 1
        self.last_message = message
        wrench, residual, r_norm = ws.wrench_residual(x, b, weights)
        iters = sol.iterations if sol is not None else 0
        t_solve = sol.solve_time_s if sol is not None else 0.0
        total = (time.perf_counter_ns() - t0) * 1e-9
        return GrfResult(
            x.reshape(ws.c, 3), GrfStatus.FALLBACK, wrench, residual, r_norm, iters, t_solve,
            total, self.solver.name, message,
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


def _check_bounds(mu: Any, f_min: Any, f_max: Any, c: int) -> tuple[Any, Any, Any]:
    """``mu``, ``f_min``, ``f_max`` per contact (scalars or (c,)), with ``f_min <= f_max``."""
    mu_a = _per_contact("mu", mu, c, positive=True, allow_inf=False)
    fmin_a = _per_contact("f_min", f_min, c, positive=False, allow_inf=False)
    fmax_a = _per_contact("f_max", f_max, c, positive=False, allow_inf=True)
    scalars = type(fmin_a) is float and type(fmax_a) is float
    if (fmin_a > fmax_a) if scalars else np.any(np.greater(fmin_a, fmax_a)):
        raise ValueError(f"f_min must not exceed f_max for any contact: {fmin_a} > {fmax_a}")
    return mu_a, fmin_a, fmax_a


def _check_alpha(alpha: Any) -> None:
    """``alpha`` must be a finite number > 0 (the QP's Hessian positive definite)."""
    if not (math.isfinite(alpha) if type(alpha) is float else np.isfinite(alpha)) or alpha <= 0:
        raise ValueError(
            f"alpha must be a finite number > 0 (H must be positive definite), got {alpha}"
        )


def _check_torque_with_gravity(J_legs: Any, tau_max: Any, g_legs: Any, c: int):
    """:func:`_check_torque`, with the bounds moved by the legs' gravity torques when given."""
    J, tau = _check_torque(J_legs, tau_max, c)
    if g_legs is None:
        return J, tau
    g = np.asarray(g_legs, dtype=float)
    if J is None or g.shape != (c, 3) or not np.all(np.isfinite(g)):
        raise ValueError(f"g_legs must be a finite ({c}, 3) array, Nm, with J_legs, tau_max")
    return J, TorqueBounds.around(tau, g)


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
    g_legs: Any = None,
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
        g_legs: optional (c, 3) the stance legs' own gravity torques, Nm (eq. 11's added
            term): the rows then bound the whole feedforward, ``|g_i - J_i^T f_i| <= tau_max``.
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
    mu_a, fmin_a, fmax_a = _check_bounds(mu, f_min, f_max, c)
    s_diag, S_full = _check_S(S)
    W_a = _check_W(W, c)
    _check_alpha(alpha)
    J, tau = _check_torque_with_gravity(J_legs, tau_max, g_legs, c)
    if solver not in ("daqp", "quadprog"):
        raise ValueError(f"solver={solver!r} is unknown; valid solvers are daqp, quadprog")
    facets = check_facets(facets)
    qp = _stateless(solver, facets, bool(inscribed))
    qp.wrench_rtol, qp.wrench_atol = float(wrench_rtol), float(wrench_atol)
    ws = qp.workspace(c, J is not None)
    weights = WrenchWeights(s_diag, S_full, float(alpha))
    res = qp._run(ws, weights, p, n, b, mu_a, fmin_a, fmax_a, W_a, J, tau, None, False, t0)
    res.wrench, res.residual = res.wrench.copy(), res.residual.copy()  # not the cache's buffers
    return res


__all__ = [
    "DEFAULT_ALPHA",
    "DEFAULT_S",
    "GrfBuild",
    "GrfQp",
    "GrfResult",
    "GrfStatus",
    "GrfWorkspace",
    "WrenchWeights",
    "normal_force_lower_bound",
    "solve_grf",
]
