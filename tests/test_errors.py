"""One error hierarchy: each concrete error is a SteepwalkError of its family, with its data."""

import pickle
import sys

import numpy as np
import pytest

from steepwalk.errors import (
    BackendError,
    ConfigError,
    GaitError,
    IdentificationError,
    KinematicsError,
    SteepwalkError,
    SweepError,
)
from steepwalk.experiments import config as scenario_config
from steepwalk.experiments import sweep
from steepwalk.experiments.sweep import ray_pool
from steepwalk.identification.com import UnobservableComError, identify_com
from steepwalk.identification.com_fit import TooFewSamplesError, identify_from_samples
from steepwalk.planning.gait import Event, InvalidTransitionError, State, transition
from steepwalk.robot.leg_kinematics import LegKinematics, UnreachableFootTargetError
from steepwalk.robot.model import HyqModel
from steepwalk.sim.mujoco_backend import SimulationDivergedError


def _raised(fn, cls):
    with pytest.raises(cls) as info:
        fn()
    return info.value


def _round_trip(err: SteepwalkError) -> SteepwalkError:
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is type(err) and str(back) == str(err)
    return back


def test_config_error_names_key_value_and_what_is_valid():
    """A bad --set raises ConfigError (a ValueError) with the key, the value and the valid range."""
    err = _raised(
        lambda: scenario_config.load_scenario("groove50", ["gait.t_swing_s=-1"]), ConfigError
    )
    assert isinstance(err, SteepwalkError) and isinstance(err, ValueError)
    assert scenario_config.ConfigError is ConfigError
    assert (err.key, err.value) == ("gait.t_swing_s", -1.0)
    assert err.valid == "must be a finite number in (0, 100]"
    assert str(err) == f"gait.t_swing_s = -1.0 is invalid: {err.valid}"
    assert _round_trip(err).key == "gait.t_swing_s"


def test_unreachable_foot_target_carries_the_legs_and_targets():
    """Strict IK of a far target raises a KinematicsError naming the leg and the targets."""
    kin = LegKinematics(HyqModel().model)
    p = np.array([[0.37, 0.33, -0.6], [-0.37, 0.33, -0.6], [0.37, -0.33, -0.6], [0, 0, -5.0]])
    err = _raised(lambda: kin.inverse(p, strict=True), UnreachableFootTargetError)
    assert isinstance(err, KinematicsError) and isinstance(err, SteepwalkError)
    assert isinstance(err, ValueError)
    assert err.legs == ("RH",)
    np.testing.assert_array_equal(_round_trip(err).p_feet_in_base, p)


def test_invalid_transition_carries_state_and_event():
    """A refused event raises a GaitError with the state and the event."""
    err = _raised(lambda: transition(State.SWING, Event.START, strict=True), InvalidTransitionError)
    assert isinstance(err, GaitError) and isinstance(err, SteepwalkError)
    assert isinstance(err, ValueError)
    assert (err.state, err.event) == (State.SWING, Event.START)
    assert _round_trip(err).event is Event.START


def test_simulation_diverged_carries_time_and_reason():
    """A diverged simulation is a BackendError (and a RuntimeError) with its time and reason."""
    err = SimulationDivergedError(1.25, "bad qacc")
    assert isinstance(err, BackendError) and isinstance(err, SteepwalkError)
    assert isinstance(err, RuntimeError)
    assert (err.time_s, err.reason) == (1.25, "bad qacc")
    assert str(err) == "simulation diverged at t = 1.2500 s: bad qacc"
    assert _round_trip(err).time_s == 1.25


def test_unobservable_com_carries_the_unseen_direction():
    """A level-trunk regression raises an IdentificationError with the null direction z."""
    F = np.array([0.0, 0.0, 850.0])
    A = np.vstack([np.cross(np.eye(3), F) * -1.0] * 2)  # [F]_x twice: z is unobservable
    err = _raised(lambda: identify_com(A, np.zeros(6)), UnobservableComError)
    assert isinstance(err, IdentificationError) and isinstance(err, SteepwalkError)
    assert isinstance(err, ValueError)
    np.testing.assert_allclose(np.abs(err.null_directions), [[0.0, 0.0, 1.0]], atol=1e-12)
    assert _round_trip(err).singular_values.shape == (3,)


def test_too_few_samples_carries_the_count_and_outcome():
    """Identification with one settled sample raises an IdentificationError (a RuntimeError)."""
    samples = {"f_feet_in_base": np.zeros((1, 4, 3)), "p_feet_in_base": np.zeros((1, 4, 3))}
    samples["outcome"] = "fell"
    err = _raised(lambda: identify_from_samples(samples), TooFewSamplesError)
    assert isinstance(err, IdentificationError) and isinstance(err, RuntimeError)
    assert (err.n_samples, err.outcome) == (1, "fell")
    assert "only 1 settled samples were collected (outcome fell)" in str(err)
    assert _round_trip(err).n_samples == 1


def test_ray_unavailable_is_a_sweep_error_with_the_install_hint(monkeypatch):
    """Without Ray the sweep raises a SweepError (a RuntimeError) whose message is the hint."""
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` now raises ImportError
    err = _raised(ray_pool.import_ray, sweep.RayUnavailableError)
    assert isinstance(err, SweepError) and isinstance(err, SteepwalkError)
    assert isinstance(err, RuntimeError)
    assert str(err) == sweep.INSTALL_HINT
    _round_trip(err)
