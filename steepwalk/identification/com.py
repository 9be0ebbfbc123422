"""CoM identification from static poses (paper section 5.2, eqs. 16-17).

The regression. When the robot is still, the ground forces ``f_i`` (forces of the ground on the
feet) balance gravity and have no net moment about the CoM ``x`` (eq. 16)::

    sum_i f_i x (p_i - x) = 0
    <=> sum_i f_i x p_i = (sum_i f_i) x x = F x x = [F]_x x,

with ``F = sum_i f_i`` and ``[F]_x`` the cross-product matrix (``[F]_x v = F x v``). Stacking one
such 3-row block per sample gives eq. (17), ``A x = b`` with ``A`` rows ``[F(t)]_x`` and ``b``
rows ``sum_i f_i(t) x p_i(t)``: exactly the paper's signs. The equation holds in any frame as
long as forces, feet and CoM are expressed in the same one; here it is the base frame, where the
CoM is (nearly) constant while the trunk moves over fixed feet.

Observability. ``[F]_x`` has rank 2 with null space ``F``: one sample fixes the CoM only up to
the line of action of the net force (a suspended body's plumb line). At rest ``F = -m g``
whatever the contacts: tilted groove walls tilt each ``f_i`` but not their sum, so with the
trunk level the net force is vertical in the base frame at every pose and the component along
the base z axis (the height of the CoM) is unobservable; ``x`` and ``y`` are. Only poses with
different trunk attitudes (gravity in different directions of the base frame) make ``A`` full
rank, and the conditioning of the z component is about ``1 / sin(tilt spread)``.
:func:`identify_com` raises :class:`UnobservableComError` when ``A`` is (numerically) rank
deficient; :func:`fix_component` solves for the other components with one fixed at a prior.

A CoM that moves with the legs. With a reference CoM ``c(t)`` per sample (the URDF's whole-body
CoM at the measured joint angles), ``x(t) = c(t) + delta`` gives ``[F]_x delta = sum_i f_i x
(p_i - c(t))``: the same ``A`` with ``b`` from :func:`com_regression`'s ``com_reference``,
which identifies the constant error ``delta`` of the model (the controller's
``com_offset_in_base_m``) instead of a posture-independent CoM.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from steepwalk.errors import IdentificationError
from steepwalk.smallmath import cross


class UnobservableComError(IdentificationError, ValueError):
    """The regression matrix is rank deficient: some CoM direction is not determined.

    Attributes:
        singular_values: singular values of ``A``, largest first.
        null_directions: (k, 3) unit directions that ``A`` does not see (rows).
    """

    def __init__(self, message: str, singular_values: np.ndarray, null_directions: np.ndarray):
        super().__init__(message)
        self.singular_values = singular_values
        self.null_directions = null_directions


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrices ``[v]_x`` of (..., 3) vectors, shape (..., 3, 3)."""
    v = np.asarray(v, dtype=float)
    S = np.zeros(v.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2] = -v[..., 2], v[..., 1]
    S[..., 1, 0], S[..., 1, 2] = v[..., 2], -v[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -v[..., 1], v[..., 0]
    return S


def com_regression(
    f_feet: np.ndarray,
    p_feet: np.ndarray,
    com_reference: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The stacked regression ``A x = b`` of eq. (17).

    Args:
        f_feet: (T, c, 3) force of the ground on each foot, N (zeros for feet in the air).
        p_feet: (T, c, 3) foot (contact point) positions, m, same frame as ``f_feet``.
        com_reference: optional (T, 3) or (3,) reference CoM per sample, m; given, ``b`` is
            ``sum_i f_i x (p_i - c)`` and the unknown is the offset ``x - c``.

    Returns:
        ``A`` (3T, 3), rows ``[sum_i f_i(t)]_x``, N; ``b`` (3T,), rows
        ``sum_i f_i(t) x (p_i(t) - c(t))``, N m.
    """
    f = np.asarray(f_feet, dtype=float)
    p = np.asarray(p_feet, dtype=float)
    if f.ndim != 3 or f.shape[-1] != 3 or f.shape != p.shape:
        raise ValueError(
            f"f_feet {f.shape} and p_feet {p.shape} must both be (T, c, 3) of the same shape"
        )
    if com_reference is not None:
        c = np.broadcast_to(np.asarray(com_reference, dtype=float), (f.shape[0], 3))
        p = p - c[:, None, :]
    F = f.sum(axis=1)
    A = skew(F).reshape(-1, 3)
    b = cross(f, p).sum(axis=1).reshape(-1)
    return A, b


@dataclass(frozen=True)
class ComEstimate:
    """A least-squares CoM estimate.

    Attributes:
        com_m: (3,) estimate, m (frame of the regression).
        residual_rms_nm: RMS of ``A x - b`` over the rows, N m (the unexplained moment).
        condition_number: ratio of the largest to the smallest singular value of the columns
            solved for (inf when rank deficient).
        singular_values: singular values of the solved columns of ``A``, N, largest first.
    """

    com_m: np.ndarray
    residual_rms_nm: float
    condition_number: float
    singular_values: np.ndarray


def identify_com(A: np.ndarray, b: np.ndarray, max_condition: float = 1e3) -> ComEstimate:
    """Least-squares solution of ``A x = b`` (the paper's ``(A^T A)^-1 A^T b``).

    Args:
        A: (m, n) regression matrix (from :func:`com_regression`, n = 3, or reduced by
            :func:`fix_component`), N.
        b: (m,) right-hand side, N m.
        max_condition: largest accepted condition number of ``A``; above it some direction is
            considered unobservable.

    Raises:
        UnobservableComError: ``A`` is rank deficient (e.g. a level trunk at every pose: the
            z component, along gravity, is not determined); the error carries the directions.
    """
    A = np.asarray(A, dtype=float)
    b = np.asarray(b, dtype=float)
    if A.ndim != 2 or b.shape != (A.shape[0],):
        raise ValueError(f"A {A.shape} and b {b.shape}: need A (m, n) and b (m,)")
    if not (np.isfinite(A).all() and np.isfinite(b).all()):
        raise ValueError("A and b must be finite")
    _, s, Vt = np.linalg.svd(A, full_matrices=False)
    smax = float(s[0]) if s.size else 0.0
    cond = float(s[0] / s[-1]) if s.size and s[-1] > 0 else float("inf")
    if smax == 0.0 or cond > max_condition:
        weak = Vt[s < smax / max_condition] if smax > 0 else np.eye(A.shape[1])
        dirs = ", ".join(np.array2string(d, precision=3) for d in weak)
        raise UnobservableComError(
            f"the CoM regression is rank deficient (condition number {cond:.3g} > "
            f"{max_condition:g}); unobservable direction(s): {dirs}. The net ground force must "
            "point in at least two directions of the regression frame over the poses (vary "
            "the trunk attitude), or fix that component with fix_component()",
            s,
            weak,
        )
    x = Vt.T @ ((Vt @ (A.T @ b)) / s**2)
    r = A @ x - b
    return ComEstimate(x, float(np.sqrt(np.mean(r**2))), cond, s)


def fix_component(
    A: np.ndarray, b: np.ndarray, index: int, value: float
) -> tuple[np.ndarray, np.ndarray]:
    """Remove the unknown ``x[index]`` by fixing it at ``value``.

    Returns:
        ``A`` without column ``index`` and ``b - A[:, index] value``.
    """
    A = np.asarray(A, dtype=float)
    return np.delete(A, index, axis=1), np.asarray(b, dtype=float) - A[:, index] * value


class RecursiveLeastSquares:
    """Recursive least squares with exponential forgetting.

    After updates with blocks ``(A_1, b_1) ... (A_k, b_k)`` the estimate minimises
    ``sum_j lambda^(k-j) |A_j x - b_j|^2 + lambda^k |x - x_0|^2_(P_0^-1)``: with ``lambda = 1``
    and a vague prior it is the batch least-squares solution; with ``lambda < 1`` it follows
    the last ``1 / (1 - lambda)`` blocks, which shows how the estimate varies over the poses.

    Args:
        n: number of unknowns.
        forgetting: forgetting factor lambda in (0, 1].
        initial: prior estimate x_0 (n,); zeros if None.
        initial_covariance: prior covariance scale P_0 = initial_covariance I (large: vague).
    """

    def __init__(
        self,
        n: int = 3,
        forgetting: float = 0.99,
        initial: np.ndarray | None = None,
        initial_covariance: float = 1e6,
    ) -> None:
        if not (0.0 < forgetting <= 1.0):
            raise ValueError(f"forgetting = {forgetting}: must be in (0, 1]")
        if n < 1:
            raise ValueError(f"n = {n}: must be >= 1")
        if not initial_covariance > 0:
            raise ValueError(f"initial_covariance = {initial_covariance}: must be > 0")
        self.n = n
        self.forgetting = float(forgetting)
        self.x = np.zeros(n) if initial is None else np.array(initial, dtype=float)
        self.P = np.eye(n) * float(initial_covariance)

    def update(self, A_k: np.ndarray, b_k: np.ndarray) -> np.ndarray:
        """Add one block of rows ``A_k x = b_k``; returns the new estimate (a copy)."""
        A_k = np.atleast_2d(np.asarray(A_k, dtype=float))
        b_k = np.atleast_1d(np.asarray(b_k, dtype=float))
        if A_k.shape[1] != self.n or b_k.shape != (A_k.shape[0],):
            raise ValueError(f"A_k {A_k.shape}, b_k {b_k.shape}: need (m, {self.n}) and (m,)")
        lam = self.forgetting
        PAt = self.P @ A_k.T
        S = lam * np.eye(A_k.shape[0]) + A_k @ PAt
        K = np.linalg.solve(S, PAt.T).T
        self.x = self.x + K @ (b_k - A_k @ self.x)
        self.P = (self.P - K @ PAt.T) / lam
        self.P = 0.5 * (self.P + self.P.T)
        return self.x.copy()


# -- the identified CoM as controller settings ------------------------------------------------
_COM_FILE_EXPECTED = "expected the com.json that `steepwalk identify-com` writes"
_JSON_KINDS = {list: "array", str: "string", int: "number", float: "number", bool: "boolean"}
_JSON_KINDS[type(None)] = "null"


def _three_numbers(path: Path, data: dict, key: str) -> np.ndarray:
    """``data[key]`` as 3 numbers (m, base frame), or a ValueError naming the file and key."""
    try:
        v = np.asarray(data[key], dtype=float)
    except (TypeError, ValueError):
        v = None
    if v is None or v.shape != (3,):
        raise ValueError(
            f"{path}: {key} = {data[key]!r} is not a list of 3 numbers; {_COM_FILE_EXPECTED}"
        )
    return v


def com_overrides_from_file(path: Path | str) -> list[str]:
    """``--set`` overrides that give the controller the CoM identified in ``com.json``.

    The controller's CoM is the URDF's whole-body CoM plus ``controller.com_offset_{x,y}_m``
    (base frame, :class:`~steepwalk.robot.model.HyqModel`), so the offsets are the identified
    CoM minus the URDF's CoM at the same postures: ``identified_offset_in_base_m`` of the file
    (or ``com_in_base_m - urdf_com_in_base_m`` when absent). Only x and y exist as settings.

    Raises:
        FileNotFoundError: there is no file at ``path``.
        ValueError: the file is not JSON, not a JSON object, lacks the keys or holds something
            else than 3 finite numbers; the message names the file and what is expected.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path} is not JSON ({exc}); {_COM_FILE_EXPECTED}") from None
    if not isinstance(data, dict):
        kind = _JSON_KINDS.get(type(data), type(data).__name__)
        raise ValueError(f"{path} holds a JSON {kind}, not an object; {_COM_FILE_EXPECTED}")
    if "identified_offset_in_base_m" in data:
        offset = _three_numbers(path, data, "identified_offset_in_base_m")
    elif "com_in_base_m" in data and "urdf_com_in_base_m" in data:
        offset = _three_numbers(path, data, "com_in_base_m") - _three_numbers(
            path, data, "urdf_com_in_base_m"
        )
    else:
        raise ValueError(
            f"{path}: needs identified_offset_in_base_m, or com_in_base_m and urdf_com_in_base_m "
            "(write it with `steepwalk identify-com`)"
        )
    if offset.shape != (3,) or not np.isfinite(offset[:2]).all():
        raise ValueError(f"{path}: the identified offset {offset.tolist()} is not 3 finite numbers")
    return [
        f"controller.com_offset_x_m={offset[0]:.6f}",
        f"controller.com_offset_y_m={offset[1]:.6f}",
    ]
