"""A ground-reaction-force distribution for your own contact set: the QP of eqs. (7)-(10).

Four feet in a V groove whose walls rise at 50 deg, then the same robot on a 30 deg incline
with too little friction (no solution: the best effort of Remark 4). For each, the forces,
and the two properties every distribution must have: equilibrium (the forces carry the
desired wrench) and cone membership (``|f_t| <= mu f_n`` at every foot).

Run: ``.venv/bin/python examples/grf_distribution.py`` (about 2 s).
"""

from __future__ import annotations

import sys

import numpy as np

from steepwalk.api import LEGS, GrfStatus, solve_grf

MASS_KG = 86.8  # HyQ of example-robot-data
GRAVITY_M_S2 = 9.81
MU = 0.5  # the friction the controller assumes (Table 1)


def groove_contacts(theta_deg: float, half_width_m: float = 0.45, half_length_m: float = 0.37):
    """Foot positions (4, 3), m, and unit normals (4, 3) on the walls of a V groove.

    The groove's bottom line is the x axis; the left wall (y > 0) rises as ``z = y tan(theta)``,
    so its normal is ``(0, -sin(theta), cos(theta))``; the right wall is its mirror image.
    """
    th = np.deg2rad(theta_deg)
    p, n = [], []
    for leg in LEGS:  # named, never by index: L/R then F/H
        x = half_length_m if leg[1] == "F" else -half_length_m
        side = 1.0 if leg[0] == "L" else -1.0
        p.append([x, side * half_width_m, half_width_m * np.tan(th)])
        n.append([0.0, -side * np.sin(th), np.cos(th)])
    return np.array(p), np.array(n)


def report(title: str, forces, p_feet_rel_com, normals, wrench_des, mu) -> bool:
    """Print the forces and check equilibrium and cone membership; True when both hold."""
    print(title)
    f_n = np.einsum("ij,ij->i", forces, normals)
    f_t = np.linalg.norm(forces - f_n[:, None] * normals, axis=1)
    for leg, f, fn, ft in zip(LEGS, forces, f_n, f_t, strict=True):
        print(
            f"  {leg}: f = [{f[0]:8.1f} {f[1]:8.1f} {f[2]:8.1f}] N  f_n = {fn:6.1f} N  "
            f"|f_t|/f_n = {ft / fn:.3f}"
        )
    force_err = np.linalg.norm(forces.sum(axis=0) - wrench_des[:3])
    moment_err = np.linalg.norm(np.cross(p_feet_rel_com, forces).sum(axis=0) - wrench_des[3:])
    in_cones = bool(np.all(f_t <= mu * f_n + 1e-6))
    print(
        f"  equilibrium: |sum f - F_des| = {force_err:.3f} N, "
        f"|sum p x f - M_des| = {moment_err:.3f} Nm"
    )
    print(
        f"  cones: max |f_t|/f_n = {np.max(f_t / f_n):.3f}, mu = {mu}: "
        f"{'inside' if in_cones else 'OUTSIDE'}"
    )
    return force_err < 1.0 and moment_err < 1.0 and in_cones


def main() -> int:
    """Solve both contact sets; exit 0 when the groove's distribution passes both checks."""
    p_feet, normals = groove_contacts(50.0)
    com_in_world = np.array([0.0, 0.0, p_feet[0, 2] + 0.6])
    wrench_des = np.array([0.0, 0.0, MASS_KG * GRAVITY_M_S2, 0.0, 0.0, 0.0])  # stand still
    # inscribed=True puts the pyramid's edges on the cone: every force is then inside it.
    res = solve_grf(
        p_feet - com_in_world,
        normals,
        wrench_des,
        mu=MU,
        f_min=10.0,
        f_max=8500.0,
        inscribed=True,
    )
    print(f"groove 50 deg, mu {MU}: status {res.status}, solve {res.solve_time_s * 1e6:.0f} us")
    ok = res.status == GrfStatus.OPTIMAL
    ok &= report("forces:", res.forces, p_feet - com_in_world, normals, wrench_des, MU)
    print("groove distribution: " + ("OK" if ok else "FAILED"))

    # No solution: on a 30 deg incline mu = 0.3 < tan(30 deg) cannot hold the robot still. The
    # QP still answers, with forces inside the cones that come closest to the wrench.
    th = np.deg2rad(30.0)
    n_incline = np.tile([-np.sin(th), 0.0, np.cos(th)], (4, 1))
    p_incline = np.array(
        [[0.37 if leg[1] == "F" else -0.37, 0.3 if leg[0] == "L" else -0.3, 0.0] for leg in LEGS]
    )
    p_incline[:, 2] = p_incline[:, 0] * np.tan(th)  # the incline rises along +x
    com_incline = np.array([0.0, 0.0, 0.6])
    bad = solve_grf(
        p_incline - com_incline,
        n_incline,
        wrench_des,
        mu=0.3,
        f_min=10.0,
        f_max=8500.0,
        inscribed=True,
    )
    print(
        f"incline 30 deg, mu 0.3: status {bad.status} (residual |A f - b|_S = "
        f"{bad.residual_norm_s:.1f}; net force {np.round(bad.wrench[:3], 1)} N)"
    )
    ok &= bad.status == GrfStatus.BEST_EFFORT
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
