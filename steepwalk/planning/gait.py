"""The static-walk state machine of Fig. 4 (section 3): explicit states, events, one transition.

The walk repeats *move CoM* -> *unload* -> *swing* (-> *searching motion*) -> *load* for each leg
of the gait sequence. :func:`transition` is the whole logic, a pure function of
``(state, event)``; :class:`GaitStateMachine` adds what is not logic: the clock (it turns phase
durations into timer events), the current swing leg, and the count of steps. The diagram is
``docs/state-machine.md``.

Transitions (every other pair is *ignored*: the state stays as it is, see below):

==========  ==================  ==========  =================================================
from        event               to          why
==========  ==================  ==========  =================================================
STAND       START               MOVE_COM    the walk begins (all four feet on the ground)
STAND       STOP                DONE        stopped before starting
MOVE_COM    TIMER_ELAPSED       UNLOAD      t_mcom elapsed: CoM is inside the next triangle
MOVE_COM    STOP                DONE        four feet down: a safe place to end
UNLOAD      TIMER_ELAPSED       SWING       t_load elapsed: f_max of the swing leg is 0
SWING       TOUCHDOWN           LOAD        early contact in the pre-touchdown motion
SWING       SWING_TIME_ELAPSED  SEARCH      t_sw elapsed without contact: searching motion
SEARCH      TOUCHDOWN           LOAD        contact found
SEARCH      WORKSPACE_LIMIT     LOAD        workspace / singularity limit: stop there, load
LOAD        TIMER_ELAPSED       MOVE_COM    t_load elapsed: next leg of the sequence
SWING       PROBE_TOUCH         SWING       a probe touched (``gait.probe_touches``): a short
                                            swing to the next probe point or the foothold
SEARCH      PROBE_TOUCH         SWING       the same, found by the searching motion
==========  ==================  ==========  =================================================

Probing (``GaitConfig.probe_touches`` > 0, active haptic exploration: the paper's conclusion,
"touching three points on the terrain and fitting a plane"): the swing leg first touches that
many probe points near its foothold; each detected contact there is a PROBE_TOUCH, which starts
a short swing (``GaitConfig.t_probe_s``, its own pre-touchdown window) to the next probe point or,
after the last, to the foothold, whose contact is the TOUCHDOWN. The leg stays unloaded
throughout; what the touches are for is the terrain belief's (``steepwalk.estimation``).

Invalid pairs are ignored rather than errors because events come from the world every cycle
(contact flags in every phase, timers, a STOP request while a leg is in the air); a state that
cannot use an event simply keeps going. ``transition(.., strict=True)`` raises
:class:`InvalidTransitionError` instead, for callers that want to catch logic errors. STOP is
only honoured with four feet on the ground: :class:`GaitStateMachine` latches a STOP request
and delivers it at the next MOVE_COM. After SEARCH hits the workspace limit the leg is loaded
where it stopped (the paper does not say what follows; loading keeps the cycle going, and the
controller's contact detection decides whether that foot can carry force).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from steepwalk.errors import GaitError
from steepwalk.planning.config import GaitConfig


class State(enum.Enum):
    """Phases of the static walk (Fig. 4)."""

    STAND = "stand"
    MOVE_COM = "move_com"
    UNLOAD = "unload"
    SWING = "swing"
    SEARCH = "search"
    LOAD = "load"
    DONE = "done"


class Event(enum.Enum):
    """What can happen to the walk."""

    START = "start"
    TIMER_ELAPSED = "timer_elapsed"
    TOUCHDOWN = "touchdown"
    SWING_TIME_ELAPSED = "swing_time_elapsed"
    WORKSPACE_LIMIT = "workspace_limit"
    STOP = "stop"
    PROBE_TOUCH = "probe_touch"


TRANSITIONS: dict[tuple[State, Event], State] = {
    (State.STAND, Event.START): State.MOVE_COM,
    (State.STAND, Event.STOP): State.DONE,
    (State.MOVE_COM, Event.TIMER_ELAPSED): State.UNLOAD,
    (State.MOVE_COM, Event.STOP): State.DONE,
    (State.UNLOAD, Event.TIMER_ELAPSED): State.SWING,
    (State.SWING, Event.TOUCHDOWN): State.LOAD,
    (State.SWING, Event.SWING_TIME_ELAPSED): State.SEARCH,
    (State.SEARCH, Event.TOUCHDOWN): State.LOAD,
    (State.SEARCH, Event.WORKSPACE_LIMIT): State.LOAD,
    (State.LOAD, Event.TIMER_ELAPSED): State.MOVE_COM,
    (State.SWING, Event.PROBE_TOUCH): State.SWING,
    (State.SEARCH, Event.PROBE_TOUCH): State.SWING,
}
"""The table of Fig. 4: ``(state, event) -> next state``."""

SWING_LEG_STATES = frozenset({State.UNLOAD, State.SWING, State.SEARCH, State.LOAD})
"""States in which one leg (the swing leg) is being unloaded, swung, searched or loaded."""


class InvalidTransitionError(GaitError, ValueError):
    """An event the state cannot handle (only with ``strict=True``).

    Attributes:
        state: the current state.
        event: the event that was refused.
    """

    def __init__(self, state: State, event: Event) -> None:
        self.state, self.event = state, event
        valid = [e.name for (s, e) in TRANSITIONS if s is state]
        super().__init__(
            f"event {event.name} is not handled in state {state.name}; "
            f"valid events there: {', '.join(valid) or 'none'}"
        )


def transition(state: State, event: Event, strict: bool = False) -> State:
    """Next state of the walk after ``event`` in ``state`` (the table of the module docstring).

    Args:
        state: the current state.
        event: what happened.
        strict: raise on a pair the table does not list instead of ignoring it.

    Raises:
        InvalidTransitionError: with ``strict``, for an unlisted pair.
    """
    nxt = TRANSITIONS.get((state, event))
    if nxt is None:
        if strict:
            raise InvalidTransitionError(state, event)
        return state
    return nxt


@dataclass(frozen=True)
class TransitionRecord:
    """One transition taken: time (s), event, and the states before and after."""

    t_s: float
    event: Event
    source: State
    target: State


class GaitStateMachine:
    """The current phase of the walk, its start time and the swing leg.

    Args:
        gait: phase durations, gait sequence and ``n_cycles`` (0: walk until stopped).
        touchdown_window_start_s: time into the swing from which a contact counts as an early
            touchdown (the pre-touchdown motion); before it, the contact flag of the foot that is
            just lifting off is ignored. Default: ``(1 - swing_touchdown_fraction) t_sw``.

    Attributes:
        state: the current :class:`State`.
        phase_start_s: time the current state was entered, s.
        step_index: steps completed (a step ends when its LOAD ends); it indexes the sequence.
        history: every transition taken, oldest first.
        probes_left: probe touches still to come in this swing (``gait.probe_touches`` when a
            swing starts).
        swing_duration_s: duration of the current swing, s: ``t_sw``, or ``t_probe_s`` after a
            probe touch.
        swing_window_s: time into the current swing from which a contact counts, s.
    """

    def __init__(self, gait: GaitConfig, touchdown_window_start_s: float | None = None) -> None:
        self.gait = gait
        if touchdown_window_start_s is None:
            touchdown_window_start_s = (1.0 - gait.swing_touchdown_fraction) * gait.t_swing_s
        self.touchdown_window_start_s = float(touchdown_window_start_s)
        self.state = State.STAND
        self.phase_start_s = 0.0
        self.step_index = 0
        self.stop_requested = False
        self.history: list[TransitionRecord] = []
        self.probes_left = 0
        self.swing_duration_s = gait.t_swing_s
        self.swing_window_s = self.touchdown_window_start_s

    @property
    def swing_leg(self) -> str:
        """The leg of the current step (in MOVE_COM: the leg about to swing)."""
        seq = self.gait.sequence
        return seq[self.step_index % len(seq)]

    @property
    def cycles_completed(self) -> int:
        """Whole gait cycles finished (a cycle is one step of every leg of the sequence)."""
        return self.step_index // len(self.gait.sequence)

    def phase_time(self, t_s: float) -> float:
        """Time spent in the current state at ``t_s``, s."""
        return t_s - self.phase_start_s

    def dispatch(self, event: Event, t_s: float, strict: bool = False) -> bool:
        """Apply one event at time ``t_s``; return True if a transition was taken.

        A PROBE_TOUCH is a transition from SWING to SWING (a new swing): it is taken and
        recorded like any other.
        """
        nxt = TRANSITIONS.get((self.state, event))
        if nxt is None:
            transition(self.state, event, strict=strict)  # raises with strict
            return False
        if self.state is State.LOAD and nxt is State.MOVE_COM:
            self.step_index += 1
        if nxt is State.SWING:
            g = self.gait
            if event is Event.PROBE_TOUCH:
                self.probes_left -= 1
                self.swing_duration_s = g.t_probe_s
                self.swing_window_s = (1.0 - g.swing_touchdown_fraction) * g.t_probe_s
            else:
                self.probes_left = g.probe_touches
                self.swing_duration_s = g.t_swing_s
                self.swing_window_s = self.touchdown_window_start_s
        self.history.append(TransitionRecord(t_s, event, self.state, nxt))
        self.state = nxt
        self.phase_start_s = t_s
        if nxt is State.MOVE_COM and self._should_stop():
            self.dispatch(Event.STOP, t_s)
        return True

    def _contact_event(self) -> Event:
        """The swing foot's contact: a probe's touch while probes are left, else the touchdown."""
        return Event.PROBE_TOUCH if self.probes_left > 0 else Event.TOUCHDOWN

    def _should_stop(self) -> bool:
        n = self.gait.n_cycles
        return self.stop_requested or (n > 0 and self.step_index >= n * len(self.gait.sequence))

    def start(self, t_s: float) -> None:
        """Begin the walk at ``t_s`` (STAND -> MOVE_COM)."""
        self.dispatch(Event.START, t_s)

    def request_stop(self, t_s: float) -> None:
        """Stop the walk as soon as four feet are down (now, in STAND or MOVE_COM)."""
        self.stop_requested = True
        self.dispatch(Event.STOP, t_s)

    def update(
        self, t_s: float, swing_foot_contact: bool = False, workspace_limit: bool = False
    ) -> bool:
        """Turn the clock and the world's flags into events; return True if the state changed.

        Args:
            t_s: current time, s.
            swing_foot_contact: the swing foot is detected in contact (from estimation).
            workspace_limit: the searching foot hit the workspace or singularity limit.
        """
        g = self.gait
        tau = self.phase_time(t_s)
        s = self.state
        if s is State.MOVE_COM and tau >= g.t_move_com_s:
            return self.dispatch(Event.TIMER_ELAPSED, t_s)
        if s in (State.UNLOAD, State.LOAD) and tau >= g.t_load_s:
            return self.dispatch(Event.TIMER_ELAPSED, t_s)
        if s is State.SWING:
            if swing_foot_contact and tau >= self.swing_window_s:
                return self.dispatch(self._contact_event(), t_s)
            if tau >= self.swing_duration_s:
                return self.dispatch(Event.SWING_TIME_ELAPSED, t_s)
        if s is State.SEARCH:
            if swing_foot_contact:
                return self.dispatch(self._contact_event(), t_s)
            if workspace_limit:
                return self.dispatch(Event.WORKSPACE_LIMIT, t_s)
        return False
