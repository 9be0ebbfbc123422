"""A small interface to the QP solvers of the GRF optimisation: a problem, a solution, solvers.

The problem is always::

    minimise    0.5 x^T H x + g^T x
    subject to  lower <= C x <= upper        (entries of lower/upper may be -inf/+inf)

"No solution" is data (:attr:`QpSolution.found` is False, :attr:`QpSolution.status` says why),
not an exception: a solver's own exceptions never leak out of :meth:`QpSolver.solve`.

Two independent implementations:

* :class:`DaqpSolver` -- DAQP (dual active set, Arnstroem et al.), natively two-sided and
  warm-startable from the previous solution: by its active set (DAQP's ``sense`` array), its
  multipliers (``dual_start``) or its primal iterate (``primal_start``);
* :class:`QuadprogSolver` -- quadprog (Goldfarb-Idnani dual method), one-sided ``C^T x >= b``:
  two-sided rows are split into the finite sides, rows with ``lower == upper`` become equalities.

Multipliers follow DAQP's sign convention in both: ``H x + g + C^T lam = 0`` with ``lam > 0``
where the upper bound is active and ``lam < 0`` where the lower one is.
"""

from __future__ import annotations

import abc
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

INF = 1e30
"""Bounds at or beyond this magnitude are infinite (DAQP's own convention)."""

_ACTIVE_UPPER = 1
_ACTIVE_LOWER = 3  # DAQP sense bits: ACTIVE (1) | LOWER (2)


@dataclass(slots=True)
class QpProblem:
    """``min 0.5 x^T H x + g^T x`` s.t. ``lower <= C x <= upper``.

    The arrays are held by reference (no copy), so a controller can keep one problem per size and
    rewrite its arrays in place every cycle.

    Attributes:
        H: (n, n) symmetric positive-definite Hessian.
        g: (n,) linear term.
        C: (m, n) constraint matrix (m may be 0).
        lower: (m,) lower bounds (``-inf`` for none).
        upper: (m,) upper bounds (``+inf`` for none).
        C_revision: incremented by whoever rewrites ``C`` in place, so that a persistent solver
            workspace knows when to upload it again (``g`` always is).
        H_revision: None (default: ``H`` is uploaded on every solve) or a counter that whoever
            rewrites ``H`` in place increments; a persistent workspace then uploads ``H`` (and
            refactors it) only when the counter has changed.
        bounds_revision: the same for ``lower`` and ``upper`` together.
    """

    H: np.ndarray
    g: np.ndarray
    C: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    C_revision: int = 0
    H_revision: int | None = None
    bounds_revision: int | None = None

    def check(self) -> None:
        """Raise ValueError naming the array whose shape or values are invalid."""
        n = self.g.shape[0] if self.g.ndim == 1 else -1
        if n < 1:
            raise ValueError(f"g must be a non-empty vector, got shape {self.g.shape}")
        if self.H.shape != (n, n):
            raise ValueError(f"H must have shape {(n, n)} to match g, got {self.H.shape}")
        if self.C.ndim != 2 or self.C.shape[1] != n:
            raise ValueError(f"C must have shape (m, {n}), got {self.C.shape}")
        m = self.C.shape[0]
        for name in ("lower", "upper"):
            if getattr(self, name).shape != (m,):
                raise ValueError(f"{name} must have shape {(m,)}, got {getattr(self, name).shape}")
        if np.any(self.lower > self.upper):
            raise ValueError("lower must not exceed upper in any row")


@dataclass(slots=True)
class QpSolution:
    """The outcome of one solve.

    Attributes:
        found: True when the solver reports an optimal solution.
        x: (n,) solution, or None when not found.
        duals: (m,) multipliers in DAQP's convention (see the module docstring), or None.
        status: ``"optimal"`` or a short reason for the failure (the solver's own words).
        solver: name of the solver.
        iterations: active-set iterations.
        solve_time_s: wall time of the solver call, s (includes its Python wrapper).
    """

    found: bool
    x: np.ndarray | None
    duals: np.ndarray | None
    status: str
    solver: str
    iterations: int = 0
    solve_time_s: float = 0.0


class QpSolver(abc.ABC):
    """A QP solver: :meth:`solve` never raises for a well-formed problem."""

    name: str = "abstract"

    @abc.abstractmethod
    def solve(self, problem: QpProblem, warm_start: QpSolution | None = None) -> QpSolution:
        """Solve ``problem``; ``warm_start`` is a previous solution of a similar problem."""


_DAQP_EXITFLAGS = {
    1: "optimal",
    2: "soft optimal",
    -1: "infeasible",
    -2: "cycling",
    -3: "unbounded",
    -4: "iteration limit",
    -5: "non-convex",
    -6: "initial working set overdetermined",
    -7: "time limit",
}


@dataclass(slots=True)
class _ModelEntry:
    """A persistent ``daqp.Model`` and the problem revisions it holds (updated in place)."""

    model: Any
    problem: QpProblem
    c_rev: int
    h_rev: int | None
    b_rev: int | None


class DaqpSolver(QpSolver):
    """DAQP, optionally warm-started from the previous solution.

    Args:
        warm_start_mode: how a previous :class:`QpSolution` seeds the next solve:
            ``"model"`` (a persistent ``daqp.Model`` per problem object: the problem data are
            updated in place and DAQP restarts from its own last working set; the fastest),
            ``"sense"`` (the previous active set through DAQP's ``sense`` array), ``"dual"``
            (its multipliers as ``dual_start``), ``"primal"`` (its x as ``primal_start``) or
            ``"none"``. Without a ``warm_start`` argument every mode solves cold and
            statelessly with ``daqp.solve``.
        **settings: DAQP settings (``primal_tol``, ``iter_limit``, ...), passed through.
    """

    name = "daqp"
    WARM_START_MODES = ("model", "sense", "dual", "primal", "none")

    def __init__(self, warm_start_mode: str = "model", **settings: float) -> None:
        if warm_start_mode not in self.WARM_START_MODES:
            raise ValueError(
                f"warm_start_mode={warm_start_mode!r} is invalid; valid modes are "
                f"{', '.join(self.WARM_START_MODES)}"
            )
        import daqp  # noqa: PLC0415 - optional heavy import kept local to the backend

        self._daqp = daqp
        self.warm_start_mode = warm_start_mode
        self.settings = dict(settings)
        self._sense: dict[int, np.ndarray] = {}
        self._models: dict[int, _ModelEntry] = {}

    def _sense_from(self, duals: np.ndarray) -> np.ndarray:
        m = duals.shape[0]
        sense = self._sense.get(m)
        if sense is None:
            sense = self._sense[m] = np.zeros(m, dtype=np.int32)
        np.not_equal(duals, 0.0, out=sense, casting="unsafe")
        sense[duals < 0.0] = _ACTIVE_LOWER
        return sense

    def _solve_model(self, problem: QpProblem, warm: bool) -> QpSolution:
        """Solve on a persistent ``daqp.Model`` kept for this problem object.

        Only what changed since the last solve is uploaded: ``g`` always, ``H`` and the bounds
        when their revision counters (if the problem keeps them) changed, ``C`` with everything.
        Uploading ``H`` makes DAQP refactor it, the dearest part of an update. The model's entry
        (:class:`_ModelEntry`) is updated in place: no allocation on our side per solve (DAQP's
        wrapper still returns new ``x`` and multiplier arrays).
        """
        key = id(problem)
        entry = self._models.get(key)
        t0 = time.perf_counter_ns()
        try:
            if entry is None or entry.problem is not problem or not warm:
                entry = self._setup(problem)
                if type(entry) is QpSolution:
                    return entry
            else:
                model = entry.model
                c_rev, h_rev, b_rev = (
                    problem.C_revision,
                    problem.H_revision,
                    problem.bounds_revision,
                )
                # positional: update(H, f, A, bupper, blower), None for what did not change
                if c_rev != entry.c_rev:
                    model.update(problem.H, problem.g, problem.C, problem.upper, problem.lower)
                    entry.c_rev, entry.h_rev, entry.b_rev = c_rev, h_rev, b_rev
                else:
                    new_h = h_rev is None or h_rev != entry.h_rev
                    if b_rev is None or b_rev != entry.b_rev:
                        model.update(problem.H if new_h else None, problem.g, None, problem.upper,
                                     problem.lower)  # fmt: skip
                        entry.b_rev = b_rev
                    else:
                        model.update(problem.H if new_h else None, problem.g)
                    entry.h_rev = h_rev
            x, _, exitflag, info = entry.model.solve()
        except Exception as exc:  # noqa: BLE001 - solver exceptions must not leak
            self._models.pop(key, None)
            return QpSolution(False, None, None, f"daqp raised {exc!r}", self.name)
        dt = (time.perf_counter_ns() - t0) * 1e-9
        if exitflag != 1 or not math.isfinite(x.dot(x)):
            self._models.pop(key, None)  # start afresh next time
            status = _DAQP_EXITFLAGS.get(int(exitflag), f"exitflag {exitflag}")
            return QpSolution(False, None, None, status, self.name, int(info["iterations"]), dt)
        return QpSolution(True, x, info["lam"], "optimal", self.name, info["iterations"], dt)

    def _setup(self, problem: QpProblem) -> _ModelEntry | QpSolution:
        """A new ``daqp.Model`` set up on ``problem`` (kept), or the failed solution."""
        key = id(problem)
        model = self._daqp.Model()
        if self.settings:
            model.settings = {**model.settings, **self.settings}
        flag = model.setup(problem.H, problem.g, problem.C, problem.upper, problem.lower)
        if isinstance(flag, tuple):
            flag = flag[0]
        if flag < 0:
            self._models.pop(key, None)
            status = _DAQP_EXITFLAGS.get(int(flag), f"setup exitflag {flag}")
            return QpSolution(False, None, None, f"setup: {status}", self.name)
        entry = _ModelEntry(
            model, problem, problem.C_revision, problem.H_revision, problem.bounds_revision
        )
        self._models[key] = entry
        return entry

    def solve(self, problem: QpProblem, warm_start: QpSolution | None = None) -> QpSolution:
        """Solve with DAQP; see :class:`QpSolver`."""
        if self.warm_start_mode == "model" and warm_start is not None:
            return self._solve_model(problem, warm_start.found)
        kwargs = self.settings
        sense = None
        if warm_start is not None and warm_start.found and self.warm_start_mode != "none":
            if self.warm_start_mode == "sense" and warm_start.duals is not None:
                if warm_start.duals.shape[0] == problem.C.shape[0]:
                    sense = self._sense_from(warm_start.duals)
            elif self.warm_start_mode == "dual" and warm_start.duals is not None:
                if warm_start.duals.shape[0] == problem.C.shape[0]:
                    kwargs = {**kwargs, "dual_start": warm_start.duals}
            elif self.warm_start_mode == "primal" and warm_start.x is not None:
                if warm_start.x.shape[0] == problem.g.shape[0]:
                    kwargs = {**kwargs, "primal_start": warm_start.x}
        t0 = time.perf_counter_ns()
        try:
            x, _, exitflag, info = self._daqp.solve(
                problem.H, problem.g, problem.C, problem.upper, problem.lower, sense, **kwargs
            )
        except Exception as exc:  # noqa: BLE001 - solver exceptions must not leak
            return QpSolution(False, None, None, f"daqp raised {exc!r}", self.name)
        dt = (time.perf_counter_ns() - t0) * 1e-9
        iterations = int(info.get("iterations", 0))
        if exitflag != 1 or not math.isfinite(x.dot(x)):
            status = _DAQP_EXITFLAGS.get(int(exitflag), f"exitflag {exitflag}")
            return QpSolution(False, None, None, status, self.name, iterations, dt)
        return QpSolution(True, x, info["lam"], "optimal", self.name, iterations, dt)


class QuadprogSolver(QpSolver):
    """quadprog (Goldfarb-Idnani), the independent second solver; no warm start.

    Two-sided rows ``lower <= c x <= upper`` become ``c x >= lower`` and ``-c x >= -upper`` for
    the finite sides; rows with ``lower == upper`` become equalities (quadprog would otherwise
    see two opposite active constraints as linearly dependent).
    """

    name = "quadprog"

    def __init__(self) -> None:
        import quadprog  # noqa: PLC0415 - optional heavy import kept local to the backend

        self._solve_qp = quadprog.solve_qp

    def solve(self, problem: QpProblem, warm_start: QpSolution | None = None) -> QpSolution:
        """Solve with quadprog; ``warm_start`` is ignored. See :class:`QpSolver`."""
        C, lo, up = problem.C, problem.lower, problem.upper
        eq = lo == up
        has_up = (up < INF) & ~eq
        has_lo = (lo > -INF) & ~eq
        G = np.concatenate((C[eq], -C[has_up], C[has_lo])).T
        b = np.concatenate((lo[eq], -up[has_up], lo[has_lo]))
        meq = int(eq.sum())
        t0 = time.perf_counter_ns()
        try:
            x, _, _, iters, lam, _ = self._solve_qp(problem.H, -problem.g, G, b, meq)
        except Exception as exc:  # noqa: BLE001 - solver exceptions must not leak
            return QpSolution(False, None, None, f"quadprog: {exc}", self.name)
        dt = (time.perf_counter_ns() - t0) * 1e-9
        if not np.all(np.isfinite(x)):
            return QpSolution(False, None, None, "quadprog: non-finite solution", self.name)
        duals = np.zeros(C.shape[0])
        n_up = int(has_up.sum())
        duals[eq] = -lam[:meq]
        duals[has_up] += lam[meq : meq + n_up]
        duals[has_lo] -= lam[meq + n_up :]
        return QpSolution(True, x, duals, "optimal", self.name, int(iters[0]), dt)


SOLVERS = ("daqp", "quadprog")
"""Names accepted by :func:`make_solver`."""


def make_solver(name: str) -> QpSolver:
    """Return a solver by name (``daqp`` or ``quadprog``), or raise ValueError naming them."""
    if name == "daqp":
        return DaqpSolver()
    if name == "quadprog":
        return QuadprogSolver()
    raise ValueError(f"solver={name!r} is unknown; valid solvers are {', '.join(SOLVERS)}")


__all__ = [
    "INF",
    "SOLVERS",
    "DaqpSolver",
    "QpProblem",
    "QpSolution",
    "QpSolver",
    "QuadprogSolver",
    "make_solver",
]
