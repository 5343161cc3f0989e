"""``KINEMATICS_BENCH_SLOWDOWN=SOLVER:FACTOR``: a deliberate slowdown, to test ``bench compare``.

Read by the benchmark suite alone (never by the library): each ``solve`` of the named
solver in a benchmark is followed by a busy wait that makes it last ``FACTOR`` times as long
by the wall clock, so a run made with it must be flagged by ``bench compare`` against a run
made without, in that solver's rows and no other. By CPU time, the clock the rows are read
by, ``ours:1.3`` made ours' 124 us solve 1.32-1.40 times as long in a process free to use both
CPUs of this project's machine, and ours' rows at the task targets 1.29-1.33 times as long in
a ``kinematics bench --quick`` run, which is pinned to one.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from arm_kinematics_gate.errors import BenchmarkOptionError, listed
from arm_kinematics_gate.ik import PeerName, SolverName

VARIABLE = "KINEMATICS_BENCH_SLOWDOWN"


@dataclass(frozen=True)
class Slowdown:
    """A solver to slow down, and by how much.

    Attributes:
        solver: the solver's name (``ours``, ``ikpy``, ...).
        factor: how many times as long each of its solves lasts, > 1.
    """

    solver: str
    factor: float

    @classmethod
    def parse(cls, value: str) -> Slowdown:
        """The slowdown of a ``SOLVER:FACTOR`` value.

        Raises:
            BenchmarkOptionError: not ``SOLVER:FACTOR``, an unknown solver (the message lists
                the solvers), or a factor that is not a finite number > 1.
        """
        names = [*SolverName, *PeerName]
        solver, _, factor = value.partition(":")
        if solver not in names:
            raise BenchmarkOptionError(
                VARIABLE, value, f"must be SOLVER:FACTOR, SOLVER one of {listed(names)}"
            )
        try:
            number = float(factor)
        except ValueError:
            number = float("nan")
        if not 1.0 < number < float("inf"):
            raise BenchmarkOptionError(VARIABLE, value, "FACTOR must be a finite number > 1")
        return cls(solver, number)

    def wrap(self, solve: Callable[..., Any]) -> Callable[..., Any]:
        """A solver class's ``solve`` that lasts ``factor`` times as long for this solver."""

        @functools.wraps(solve)
        def slowed(solver: Any, *args: Any, **kwargs: Any) -> Any:
            if solver.name != self.solver:
                return solve(solver, *args, **kwargs)
            # The wall clock, read in 0.2 us (the CPU clock is a 3 us system call on this
            # project's machines); the run is pinned to one CPU, where the two agree when quiet.
            start = time.perf_counter()
            result = solve(solver, *args, **kwargs)
            end = start + self.factor * (time.perf_counter() - start)
            # A busy wait: the rows are timed by CPU time, which a sleep would not add to.
            while time.perf_counter() < end:
                pass
            return result

        return slowed
