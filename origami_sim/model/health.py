"""Health of a running MuJoCo simulation: warnings, divergence, and MuJoCo's own log.

MuJoCo reports trouble in two ways: it counts warnings in ``MjData.warning`` (and resets a
blown-up state itself), and it prints each one through ``mju_user_warning``, which by default
appends to ``MUJOCO_LOG.TXT`` in the current directory, i.e. in the user's tree.
:func:`route_mujoco_warnings` (run when this module is imported) sends those messages to
Python's logging instead (logger ``origami_sim.mujoco``); :func:`first_warning` reads the
counters, as dm_control's ``check_invalid_state`` does, so the simulation and the envs stop
on the same conditions.
"""

from __future__ import annotations

import logging

import mujoco
import numpy as np

LOG = logging.getLogger("origami_sim.mujoco")

#: (index, name) of every MuJoCo warning counter.
WARNINGS = [
    (int(getattr(mujoco.mjtWarning, w)), w)
    for w in dir(mujoco.mjtWarning)
    if w.startswith("mjWARN_")
]


def _to_logging(message: bytes | str) -> None:
    LOG.warning("MuJoCo: %s", message.decode() if isinstance(message, bytes) else message)


def route_mujoco_warnings() -> None:
    """Send MuJoCo's warning messages to logging, never to MUJOCO_LOG.TXT (idempotent)."""
    mujoco.set_mju_user_warning(_to_logging)


def first_warning(d: mujoco.MjData) -> str | None:
    """The first MuJoCo warning counted so far in ``d``, by name, or None."""
    counts = d.warning.number  # every counter in one call (asked at every env step)
    if not counts.any():
        return None
    for i, name in WARNINGS:
        if counts[i] > 0:
            return f"MuJoCo warning {name}"
    return None  # pragma: no cover - a counter outside mjtWarning


def fatal(e: mujoco.FatalError, d: mujoco.MjData) -> str:
    """A one-line reason for a MuJoCo error raised by a step: its first line, with the
    contact count (a sheet that crumples makes thousands of contacts and overflows MuJoCo's
    arena: measured on the Huffman waterbomb set to 100 % at once, 14,481 contacts)."""
    lines = str(e).splitlines()
    return f"MuJoCo error with {d.ncon} contacts: {lines[0] if lines else repr(e)}"


def diverged(d: mujoco.MjData) -> str | None:
    """Why ``d`` has diverged (a MuJoCo warning or a non-finite state), or None."""
    bad = first_warning(d)
    if bad is None and not np.isfinite(d.qpos).all():
        bad = "non-finite state"
    return bad


route_mujoco_warnings()
