"""steepwalk's errors: one base, one family per layer, each error carrying what explains it.

Every error steepwalk raises on purpose derives from :class:`SteepwalkError`, so a caller can
catch them all at once; each family derives from it and, where callers have long caught a
built-in exception, also from that built-in (a :class:`ConfigError` is still a ``ValueError``).
The concrete errors live beside the code that raises them and are importable from there:

* :class:`ConfigError` (raised by the scenario loader and the layers' config classes):
  ``key``, ``value``, ``valid``;
* :class:`KinematicsError` > ``robot.leg_kinematics.UnreachableFootTargetError``: ``legs``,
  ``p_feet_in_base``; ``planning.swing.FootholdOutOfReachError``: ``leg``, ``time_s``,
  ``p_target_in_base``;
* :class:`GaitError` > ``planning.gait.InvalidTransitionError``: ``state``, ``event``;
* :class:`BackendError` > ``sim.mujoco_backend.SimulationDivergedError``: ``time_s``,
  ``reason``;
* :class:`IdentificationError` > ``identification.com.UnobservableComError``:
  ``singular_values``, ``null_directions``; ``identification.com.TooFewSamplesError``:
  ``n_samples``, ``outcome``;
* :class:`SweepError` > ``experiments.sweep.RayUnavailableError``: the install hint (its
  message).

Errors pickle with their attributes whatever their constructor's signature (a sweep's worker
process sends them back to the parent), see :meth:`SteepwalkError.__reduce__`.
"""

from __future__ import annotations

from typing import Any


def _rebuild(cls: type, args: tuple, state: dict) -> SteepwalkError:
    """Unpickle an error without calling its constructor (whose signature may differ)."""
    err = cls.__new__(cls)
    err.args = args
    err.__dict__.update(state)
    return err


class SteepwalkError(Exception):
    """Base of every error steepwalk raises on purpose."""

    def __reduce__(self):
        """Pickle as (class, message args, attributes): subclasses take other arguments."""
        return _rebuild, (type(self), self.args, dict(self.__dict__))


class ConfigError(SteepwalkError, ValueError):
    """An invalid scenario file or value; the message names the key, the value, the valid range.

    Args:
        message: the whole message (what the user sees).
        key: the offending ``section.key`` (None when the error is not about one key, e.g.
            malformed TOML or an unknown section).
        value: the offending value as given (None with no key).
        valid: what would have been valid (None when the message says it otherwise).
    """

    def __init__(
        self, message: str, key: str | None = None, value: Any = None, valid: str | None = None
    ) -> None:
        super().__init__(message)
        self.key, self.value, self.valid = key, value, valid

    @classmethod
    def invalid(cls, key: str, value: Any, valid: str) -> ConfigError:
        """The standard message ``{key} = {value!r} is invalid: {valid}``, with its data."""
        return cls(f"{key} = {value!r} is invalid: {valid}", key=key, value=value, valid=valid)


class KinematicsError(SteepwalkError):
    """A kinematic request the robot cannot satisfy (e.g. a foot target out of reach)."""


class GaitError(SteepwalkError):
    """A request the gait's state machine cannot honour (e.g. an event its state refuses)."""


class BackendError(SteepwalkError):
    """The simulated (or, later, real) robot behind the Backend boundary failed."""


class IdentificationError(SteepwalkError):
    """An identification whose data cannot determine what it is asked for."""


class SweepError(SteepwalkError):
    """A sweep that cannot run as asked (invalid values are :class:`ConfigError`)."""


__all__ = [
    "BackendError",
    "ConfigError",
    "GaitError",
    "IdentificationError",
    "KinematicsError",
    "SteepwalkError",
    "SweepError",
]
