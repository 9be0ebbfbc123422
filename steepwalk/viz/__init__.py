"""Seeing a run: a browser replay page, a rerun recording and an MCAP file, all from its outputs.

Everything here reads a finished run directory (``summary.json`` and ``log.npz``) and never
touches a simulation: :mod:`steepwalk.viz.scene` turns the log into one :class:`ReplayScene`
(meshes, link poses from Pinocchio's forward kinematics, forces, friction pyramids, CoM, gait
state), and the writers draw that same scene:

* :mod:`steepwalk.viz.replay_html`: ``replay.html``, one self-contained three.js page;
* :mod:`steepwalk.viz.rerun_recording`: ``run.rrd`` for the rerun viewer (extra ``[viz]``);
* :mod:`steepwalk.viz.mcap_export`: ``run.mcap`` with Foxglove's schemas (extra ``[viz]``);

with the plots' series named once in :mod:`steepwalk.viz.series`, and headless Chromium for
screenshots and load times of pages in :mod:`steepwalk.viz.headless` (tests, docs/replay.md).

Layering: this package sits above :mod:`steepwalk.experiments` and below the command line; it
imports the robot description, the terrain, the friction pyramid and the run log, and nothing
but the CLI imports it.
"""
