"""The compliant run's reference, solved on a second core while MuJoCo folds.

A compliant job checks MuJoCo's settled sheet against the quasi-static solver
(:func:`origami_sim.kinematics.compliant.fold_static`) at every fold percent it settled. The
two are independent, so on a machine with two cores or more the solver runs in a process of
its own from the start, over every percent asked for, handing back each state as it is
solved (:func:`~origami_sim.kinematics.compliant.static_states`); when MuJoCo stops (the
last percent, or contact earlier), the job takes the states up to where MuJoCo got and
stops the solver. The states are those the solver gives in the job's own process: the path
visits the same fold percents whichever are asked for beyond (its fixed grid), so a prefix
of the percents gives the same states. On one core it is solved after the run, as before.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import time
from multiprocessing.connection import Connection
from typing import Any

from origami_sim.errors import OrigamiError
from origami_sim.kinematics import compliant as bh

#: How often the job looks whether the solver's process still lives while it waits [s].
POLL_S = 0.5


def _solve(model: bh.BarHinge, percents: list[float], out: Connection) -> None:
    """The solver's process: each state down the pipe, then None; or ("error", message). At
    a lower priority: on a busy machine it takes the cores' idle time, not MuJoCo's."""
    if hasattr(os, "nice"):
        os.nice(10)
    try:
        for state in bh.static_states(model, percents, strict=False):
            out.send(state)
        out.send(None)
    except OrigamiError as e:
        out.send(("error", str(e)))
    finally:
        out.close()


class Reference:
    """The reference of one compliant run: started at once on a second core where there is
    one (:meth:`start`), its path up to MuJoCo's last percent taken after the run
    (:meth:`path`); ``seconds`` is the wall time the job spent on it after the run (waiting
    for the second core's states, or solving them itself), ``background`` whether it ran on
    a second core."""

    def __init__(self, model: bh.BarHinge, percents: list[float], background: bool) -> None:
        self.model, self.percents, self.background = model, percents, background
        self.seconds = 0.0
        self._proc: Any = None
        self._conn: Connection | None = None
        self._states: list[bh.StaticState] = []
        self._error: str | None = None
        self._done = False
        if background:
            ctx = mp.get_context("spawn")  # no fork of a process that holds MuJoCo and threads
            recv, send = ctx.Pipe(duplex=False)
            self._proc = ctx.Process(target=_solve, args=(model, percents, send), daemon=True)
            self._proc.start()
            send.close()
            self._conn = recv

    @classmethod
    def start(cls, model: bh.BarHinge, percents: list[float]) -> Reference:
        """In a second process where this machine has two cores or more, unless the
        environment's ``ORIGAMI_SIM_REFERENCE_PROCESS`` is "0"."""
        cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else 1
        wanted = os.environ.get("ORIGAMI_SIM_REFERENCE_PROCESS", "1") != "0"
        return cls(model, percents, background=wanted and cores >= 2)

    def path(self, upto: int) -> bh.StaticPath:
        """The reference's states at the first ``upto`` percents (fewer where the solver
        stopped converging); raises OrigamiError where it could not reach the first."""
        t0 = time.perf_counter()
        try:
            if self._conn is None:
                states = list(bh.static_states(self.model, self.percents[:upto], strict=False))
            else:
                states = self._receive(upto)
        finally:
            self.close()
            self.seconds = time.perf_counter() - t0
        return bh.static_path(self.model, states)

    def _receive(self, upto: int) -> list[bh.StaticState]:
        """States from the solver's process until ``upto`` of them, its end or its error."""
        assert self._conn is not None
        while len(self._states) < upto and not self._done:
            if not self._conn.poll(POLL_S):
                if self._proc.is_alive() or self._conn.poll():
                    continue
                raise self._died()
            try:
                item = self._conn.recv()
            except EOFError:  # its end of the pipe closed: the process is gone
                self._proc.join(timeout=5)
                raise self._died() from None
            if item is None:
                self._done = True
            elif isinstance(item, tuple) and item and item[0] == "error":
                self._error, self._done = str(item[1]), True
            else:
                self._states.append(item)
        if self._error is not None and not self._states:
            raise OrigamiError(self._error)
        return self._states[:upto]

    def _died(self) -> OrigamiError:
        return OrigamiError(
            f"the quasi-static reference's process ended (status {self._proc.exitcode}) "
            f"before fold percent {self.percents[len(self._states)]:g}"
        )

    def close(self) -> None:
        """Stop the solver's process (it may be solving percents MuJoCo never reached)."""
        if self._proc is not None:
            if self._proc.is_alive():
                self._proc.terminate()
            self._proc.join(timeout=5)
            self._proc = None
        if self._conn is not None:
            self._conn.close()
            self._conn = None
