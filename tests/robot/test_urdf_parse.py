"""The URDF reader (steepwalk/robot/urdf_parse.py)."""

import numpy as np

from steepwalk.robot.description import hyq_description
from steepwalk.robot.urdf_parse import parse_urdf, rpy_to_matrix


def test_hyq_urdf_reads_its_joints_limits_and_mass():
    """HyQ's URDF: 12 revolute joints of 150 Nm effort; the links' masses sum to the model's."""
    links, joints = parse_urdf()
    leg = [j for j in joints if j.type == "revolute"]
    assert len(leg) == 12 and all(j.effort == 150.0 for j in leg)
    total = sum(link.inertial.mass for link in links.values())
    assert abs(total - hyq_description().mass_kg) < 1e-9


def test_rpy_is_rz_ry_rx():
    """rpy_to_matrix(r, p, y) = Rz(y) Ry(p) Rx(r), a rotation."""
    r, p, y = 0.3, -0.2, 1.1
    c, s = np.cos, np.sin
    Rx = np.array([[1, 0, 0], [0, c(r), -s(r)], [0, s(r), c(r)]])
    Ry = np.array([[c(p), 0, s(p)], [0, 1, 0], [-s(p), 0, c(p)]])
    Rz = np.array([[c(y), -s(y), 0], [s(y), c(y), 0], [0, 0, 1]])
    R = rpy_to_matrix(np.array([r, p, y]))
    np.testing.assert_allclose(R, Rz @ Ry @ Rx, atol=1e-15)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-15)
