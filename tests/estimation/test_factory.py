"""The estimator factory: controller.estimator picks the class, estimate() feeds either."""

import numpy as np

from steepwalk.estimation.config import EstimatorConfig
from steepwalk.estimation.factory import estimate, make_estimator
from steepwalk.estimation.fused import FusedStateEstimator
from steepwalk.estimation.state_estimator import StateEstimator
from steepwalk.robot.model import HyqModel
from steepwalk.sim.backend import MockBackend

Q0 = np.array([-0.2, 0.695, -1.399, -0.2, -0.695, 1.399] * 2)


def test_the_key_picks_the_estimator_and_both_estimate_a_mock_observation():
    """kinematic builds the StateEstimator, fused the FusedStateEstimator; both give the start."""
    model, p0 = HyqModel(), np.array([0.0, 0.0, 0.6])
    obs = MockBackend().reset(p0, np.eye(3), Q0)
    for kind, cls in (("kinematic", StateEstimator), ("fused", FusedStateEstimator)):
        est = make_estimator(EstimatorConfig(estimator=kind), model, p0, Q0, np.eye(3))
        assert type(est) is cls
        s = estimate(est, obs, np.ones(4, bool), np.array([[0.0, 0.0, 1.0]] * 4))
        np.testing.assert_allclose(s.p_base_in_world, p0, atol=1e-12)
