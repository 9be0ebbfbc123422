"""Contacts on shaped terrains: creep of the rigid stand-in on height fields against planes.

``docs/contacts.md``'s measurement (HyQ's 87 kg rigid body on four foot spheres, no
controller, 10 s at rest in the 50 deg groove, mu 1.0) repeated on the world's height fields
(:func:`steepwalk.sim.world.add_height_fields`): the planar groove as planes, the same groove
as height fields (no roughness: ``divergence_deg = 1e-9`` makes it a shaped terrain), and the
1.5 cm rough groove (``groove50-irregular``'s walls) at three seeds. The level body starts on
its highest foot and seats itself on the others: motion after ``--settle`` s counts as creep.
Also the height fields' cost: the rigid body's mean ``mj_step`` (the whole robot's is in
``steepwalk bench --loop --set terrain.roughness_m=0.015``).

Usage::

    python tools/terrain_contacts.py --settle 3
"""

from __future__ import annotations

import argparse
import os

from steepwalk.shaped_terrain import terrain_from_config
from steepwalk.sim.config import SimConfig
from steepwalk.sim.contact_check import rest_rigid_body
from steepwalk.terrain import TerrainConfig, TerrainGeometry


def _rough(seed: int):
    return terrain_from_config(
        TerrainConfig(roughness_m=0.015, roughness_wavelength_m=0.5, seed=seed)
    )


def main() -> None:
    """Print the creep and cost table of docs/terrain.md."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--settle", type=float, default=3.0, help="seconds before creep counts")
    args = ap.parse_args()
    rows = [
        ("50 deg groove, planes", TerrainGeometry.from_degrees("groove", 50.0)),
        ("50 deg groove, height fields", terrain_from_config(TerrainConfig(divergence_deg=1e-9))),
    ] + [(f"1.5 cm rough groove, seed {s}", _rough(s)) for s in (0, 1, 2)]
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"{'case (10 s at rest, mu 1.0)':34s} {'seating':>8s} {'after':>8s} {'last 1 s':>9s} "
          f"{'mj_step':>8s}")  # fmt: skip
    print(f"{'':34s} {'(mm)':>8s} {'(mm)':>8s} {'(mm/s)':>9s} {'(us)':>8s}")
    for label, terrain in rows:
        r = rest_rigid_body(terrain, 1.0, SimConfig(), duration_s=10.0, settle_s=args.settle)
        print(
            f"{label:34s} {r.foot_slip_m * 1e3:8.3f} {r.foot_slip_after_settle_m * 1e3:8.3f} "
            f"{r.creep_last_s_mm_s:9.4f} {r.mj_step_us:8.1f}"
        )


if __name__ == "__main__":
    main()
