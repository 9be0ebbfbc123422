"""Tests of the static-walk state machine (steepwalk.planning.gait): one per transition."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from steepwalk.planning.config import GaitConfig
from steepwalk.planning.gait import (
    TRANSITIONS,
    Event,
    GaitStateMachine,
    InvalidTransitionError,
    State,
    transition,
)

GAIT = GaitConfig()


def test_stand_start_moves_com():
    """STAND --START--> MOVE_COM."""
    assert transition(State.STAND, Event.START) is State.MOVE_COM


def test_stand_stop_done():
    """STAND --STOP--> DONE."""
    assert transition(State.STAND, Event.STOP) is State.DONE


def test_move_com_timer_unloads():
    """MOVE_COM --TIMER_ELAPSED--> UNLOAD."""
    assert transition(State.MOVE_COM, Event.TIMER_ELAPSED) is State.UNLOAD


def test_move_com_stop_done():
    """MOVE_COM --STOP--> DONE."""
    assert transition(State.MOVE_COM, Event.STOP) is State.DONE


def test_unload_timer_swings():
    """UNLOAD --TIMER_ELAPSED--> SWING."""
    assert transition(State.UNLOAD, Event.TIMER_ELAPSED) is State.SWING


def test_swing_early_touchdown_loads():
    """SWING --TOUCHDOWN--> LOAD (early contact)."""
    assert transition(State.SWING, Event.TOUCHDOWN) is State.LOAD


def test_swing_time_elapsed_searches():
    """SWING --SWING_TIME_ELAPSED--> SEARCH (no contact by the end of the swing)."""
    assert transition(State.SWING, Event.SWING_TIME_ELAPSED) is State.SEARCH


def test_search_touchdown_loads():
    """SEARCH --TOUCHDOWN--> LOAD."""
    assert transition(State.SEARCH, Event.TOUCHDOWN) is State.LOAD


def test_search_workspace_limit_loads():
    """SEARCH --WORKSPACE_LIMIT--> LOAD."""
    assert transition(State.SEARCH, Event.WORKSPACE_LIMIT) is State.LOAD


def test_load_timer_moves_com():
    """LOAD --TIMER_ELAPSED--> MOVE_COM."""
    assert transition(State.LOAD, Event.TIMER_ELAPSED) is State.MOVE_COM


def test_invalid_pairs_ignored_or_raise():
    """Unlisted pairs keep the state, or raise naming the valid events with strict=True."""
    for s in State:
        for e in Event:
            if (s, e) not in TRANSITIONS:
                assert transition(s, e) is s
    with pytest.raises(InvalidTransitionError, match="valid events there: TOUCHDOWN"):
        transition(State.SWING, Event.STOP, strict=True)
    assert transition(State.DONE, Event.START) is State.DONE


def test_diagram_lists_every_transition():
    """docs/state-machine.md has one line per transition of the table, and no other."""
    doc = Path(__file__).resolve().parents[2] / "docs" / "state-machine.md"
    lines = re.findall(r"^\s*(\w+) --> (\w+) : (\w+)\s*$", doc.read_text(), flags=re.M)
    drawn = {(State[a], Event[e]): State[b] for a, b, e in lines if a != "[*]"}
    assert drawn == TRANSITIONS


def _run_to(m: GaitStateMachine, state: State, t: float, dt: float = 0.01, **flags) -> float:
    while m.state is not state:
        t += dt
        m.update(t, **flags)
        assert t < 1000
    return t


def test_machine_timers_and_leg_sequence():
    """Timers drive the phases; after LOAD the next leg of the sequence (RH, RF, LH, LF) comes."""
    m = GaitStateMachine(GAIT)
    m.start(0.0)
    assert m.state is State.MOVE_COM and m.swing_leg == "RH"
    t = _run_to(m, State.UNLOAD, 0.0)
    assert t == pytest.approx(GAIT.t_move_com_s, abs=0.011)
    t = _run_to(m, State.SWING, t)
    t = _run_to(m, State.SEARCH, t)  # no contact at all: searching motion
    assert m.phase_time(t) == 0.0
    m.update(t + 0.5, swing_foot_contact=True)
    assert m.state is State.LOAD
    t = _run_to(m, State.MOVE_COM, t + 0.5)
    assert m.swing_leg == "RF" and m.step_index == 1


def test_machine_early_touchdown_only_in_pre_touchdown():
    """A contact at lift-off is ignored; in the pre-touchdown window it ends the swing."""
    m = GaitStateMachine(GAIT)
    m.start(0.0)
    t = _run_to(m, State.SWING, 0.0)
    t0 = t
    m.update(t + 0.01, swing_foot_contact=True)
    assert m.state is State.SWING
    t_window = t0 + (1 - GAIT.swing_touchdown_fraction) * GAIT.t_swing_s
    m.update(t_window + 0.01, swing_foot_contact=True)
    assert m.state is State.LOAD
    assert m.history[-1].event is Event.TOUCHDOWN


def test_machine_search_workspace_limit():
    """In the searching motion a workspace limit ends the search and loads the leg."""
    m = GaitStateMachine(GAIT)
    m.start(0.0)
    t = _run_to(m, State.SEARCH, 0.0)
    m.update(t + 0.1, workspace_limit=True)
    assert m.state is State.LOAD and m.history[-1].event is Event.WORKSPACE_LIMIT


def test_machine_stops_after_n_cycles_and_on_request():
    """With n_cycles the walk ends in DONE at the MOVE_COM after the last load; STOP latches."""
    m = GaitStateMachine(GaitConfig(n_cycles=1))
    m.start(0.0)
    t = 0.0
    while m.state is not State.DONE:
        t += 0.05
        m.update(t, swing_foot_contact=True)
        assert t < 200
    assert m.cycles_completed == 1 and m.step_index == 4
    m2 = GaitStateMachine(GAIT)
    m2.start(0.0)
    t = _run_to(m2, State.SWING, 0.0)
    m2.request_stop(t)
    assert m2.state is State.SWING  # a leg in the air: deferred
    _run_to(m2, State.DONE, t, swing_foot_contact=True)
    assert m2.history[-1].source is State.MOVE_COM


def test_probe_touches_restart_the_swing_then_the_last_contact_lands():
    """gait.probe_touches = 2: two contacts are PROBE_TOUCH (SWING -> SWING), the third lands.

    After a probe touch the swing lasts ``t_probe_s`` with its own pre-touchdown window (a
    contact before it, the probing foot still down, is ignored); its time elapsing starts the
    search, where a contact is the next probe touch; after the last probe the contact is the
    TOUCHDOWN, and the next swing has its probes again.
    """
    g = GaitConfig(probe_touches=2, t_probe_s=0.8)
    m = GaitStateMachine(g)
    m.start(0.0)
    t = _run_to(m, State.SWING, 0.0)
    assert m.probes_left == 2 and m.swing_duration_s == g.t_swing_s
    t += m.swing_window_s + 0.01
    assert m.update(t, swing_foot_contact=True)
    assert m.state is State.SWING and m.history[-1].event is Event.PROBE_TOUCH
    assert m.probes_left == 1 and m.swing_duration_s == pytest.approx(0.8)
    assert m.swing_window_s == pytest.approx((1.0 - g.swing_touchdown_fraction) * 0.8)
    assert not m.update(t + 0.01, swing_foot_contact=True)  # still down: ignored
    assert m.update(t + 0.81) and m.state is State.SEARCH  # t_probe elapsed: search
    assert m.update(t + 0.9, swing_foot_contact=True)
    assert m.state is State.SWING and m.probes_left == 0
    t2 = t + 0.9 + m.swing_window_s + 0.01
    assert m.update(t2, swing_foot_contact=True) and m.state is State.LOAD
    assert m.history[-1].event is Event.TOUCHDOWN
    _run_to(m, State.SWING, t2)
    assert m.probes_left == 2 and m.swing_duration_s == g.t_swing_s
