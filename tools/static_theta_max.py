"""The static prediction of each robot's steepest groove (docs/robots.md's table).

For every robot and groove angle 30-70 deg in 5 deg steps, the least peak torque ratio on
three feet over the posture grid (:mod:`steepwalk.experiments.static_limits`), with the
friction pyramids at ``mu`` (the true 1.0, and the controller's 0.5), and the predicted
theta_max (the largest angle whose ratio is <= 1).

Usage::

    python tools/static_theta_max.py
"""

from __future__ import annotations

from steepwalk.experiments.static_limits import predicted_theta_max, static_ratio
from steepwalk.robot.description import ROBOT_NAMES

THETAS_DEG = tuple(range(30, 71, 5))


def main() -> None:
    """Print one Markdown table per friction coefficient."""
    for mu in (1.0, 0.5):
        print(f"\nmu = {mu}: least peak |tau| / limit on three feet (joint at the peak)\n")
        print("| robot | " + " | ".join(f"{t} deg" for t in THETAS_DEG) + " | theta_max |")
        print("|---|" + "---|" * (len(THETAS_DEG) + 1))
        for name in ROBOT_NAMES:
            rs = [static_ratio(name, float(t), mu) for t in THETAS_DEG]
            cells = [f"{r.ratio:.2f} {r.joint.split('_')[-1]}" if r.joint else "-" for r in rs]
            top = predicted_theta_max(rs)
            text = "< 30" if top is None else f"{top:g}"
            if top == THETAS_DEG[-1]:
                text = f">= {top:g}"  # the grid's end, not a limit found
            print(f"| {name} | " + " | ".join(cells) + f" | {text} |")


if __name__ == "__main__":
    main()
