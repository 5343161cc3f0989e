"""Progress of a child pytest run (``verify``, ``bench``): what it reports, what the user sees.

In the child, this module is a pytest plugin (``-p arm_kinematics_gate.progress``) appending a
JSON line per event (tests collected, each test started and finished) to the file
:data:`PROGRESS_VARIABLE` names. pytest's own reporting hooks see the same tests in one process
and under pytest-xdist (whose controller receives every worker's reports).

In the parent, :func:`run_watched` runs the child and feeds those events to a :class:`Progress`:
on a terminal a live bar (tqdm), elsewhere (CI logs) a line per finished test module and at
least every 10 s: tests done of all, the one running, the time spent and the time left.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
import time
from collections.abc import Sequence
from contextlib import ExitStack
from pathlib import Path
from typing import IO, Any

import pytest

# The child's event file; set only by run_watched, so the plugin is inert anywhere else.
PROGRESS_VARIABLE = "ARM_KINEMATICS_GATE_PROGRESS"
PLUGIN = "arm_kinematics_gate.progress"
# In a log (no terminal), the longest silence between two lines [s].
LOG_EVERY_S = 10.0
POLL_S = 0.2


# --- the child: pytest hooks ---------------------------------------------------------------


def pytest_configure(config: pytest.Config) -> None:
    """Report this run's events, unless it is an xdist worker (the controller reports them)."""
    path = os.environ.get(PROGRESS_VARIABLE)
    if path and not hasattr(config, "workerinput"):
        config.pluginmanager.register(_Events(Path(path)), "arm_kinematics_gate-progress-events")


class _Events:
    """Appends the run's events to the progress file, one JSON object a line."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def emit(self, **event: Any) -> None:
        with open(self.path, "a", encoding="utf-8") as out:
            out.write(json.dumps(event) + "\n")

    def pytest_collection_finish(self, session: pytest.Session) -> None:
        """The number of tests to run, in one process."""
        self.emit(total=len(session.items))

    @pytest.hookimpl(optionalhook=True)
    def pytest_xdist_node_collection_finished(self, node: Any, ids: Sequence[str]) -> None:
        """Under xdist every worker collects the same tests: the run's total is one worker's."""
        self.emit(total=len(ids))

    def pytest_runtest_logstart(self, nodeid: str) -> None:
        """A test starts."""
        self.emit(start=nodeid)

    def pytest_runtest_logreport(self, report: pytest.TestReport) -> None:
        """A test has finished when its teardown is reported (skipped tests have one too)."""
        if report.when == "teardown":
            self.emit(done=report.nodeid)


# --- the parent: what the user sees ---------------------------------------------------------


class Progress:
    """Shows a child run's progress on ``stream``.

    Args:
        label: what runs, e.g. the arm's name.
        stream: where to write (the command's standard error).
        live: redraw one bar in place (a terminal), else print log lines.
        clock: seconds since some start (``time.monotonic``; a test passes its own).
    """

    def __init__(
        self, label: str, stream: IO[str], *, live: bool, clock: Any = time.monotonic
    ) -> None:
        self.stream, self.clock = stream, clock
        self.start = self.logged_at = clock()
        self.label, self.total, self.done, self.running = label, 0, 0, ""
        self.bar: Any = None
        if live:
            # tqdm draws and clears the bar itself (no control codes written by hand). The size
            # is shutil's, which falls back to 80 x 24 on a terminal that reports none (tqdm
            # would hide its bar below a screen of -1 rows).
            from tqdm import tqdm

            size = shutil.get_terminal_size()
            self.bar = tqdm(
                desc=label,
                file=stream,
                unit="test",
                leave=False,
                ncols=size.columns,
                nrows=size.lines,
            )

    def event(self, event: dict[str, Any]) -> None:
        """Take one event of the child (``total``, ``start`` or ``done``)."""
        if "total" in event:
            self.total = int(event["total"])
            if self.bar is not None:
                self.bar.reset(total=self.total)
        elif "start" in event:
            starting = str(event["start"])
            # A module done: the log's line for it, before the next module's first test.
            next_module = bool(self.running) and (
                starting.split("::")[0] != self.running.split("::")[0]
            )
            self.running = starting
            if self.bar is not None:
                self.bar.set_postfix_str(_short(self.running), refresh=True)
            elif next_module:
                self._log()
        elif "done" in event:
            self.done += 1
            if self.bar is not None:
                self.bar.update(1)
            elif self.done == self.total or self.clock() - self.logged_at >= LOG_EVERY_S:
                self._log()

    def restart(self, label: str) -> None:
        """Show another child run from here on (the next pass of a benchmark run)."""
        self.label, self.done, self.running = label, 0, ""
        if self.bar is not None:
            self.bar.set_description_str(label, refresh=False)

    def close(self) -> None:
        """Remove the live bar (the command's own lines follow)."""
        if self.bar is not None:
            self.bar.close()

    def line(self) -> str:
        """The log line: tests done of all, the one running, time spent and time left."""
        elapsed = self.clock() - self.start
        left = ""
        if 0 < self.done < self.total:
            left = f", about {elapsed / self.done * (self.total - self.done):.0f} s left"
        running = f"; running {_short(self.running)}" if self.done < self.total else ""
        return (
            f"{self.label}: {self.done}/{self.total or '?'} tests in {elapsed:.0f} s{left}{running}"
        )

    def _log(self) -> None:
        self.logged_at = self.clock()
        print(self.line(), file=self.stream, flush=True)


def _short(nodeid: str) -> str:
    """``test_x.py::test_y[arm]`` of a node id, without its folders."""
    return nodeid.rsplit("/", 1)[-1]


def run_watched(
    command: Sequence[str], env: dict[str, str], progress: Progress | None, *, capture: bool
) -> subprocess.CompletedProcess[str]:
    """Run a child pytest, showing its progress; its output captured (``capture``) or not.

    Args:
        command: the child's command line (the plugin is added to it).
        env: its environment.
        progress: where to show the progress, or None for none.
        capture: keep the child's standard output and error (else they are this process's).
    """
    # The plugin is loaded with or without progress: hypothesis draws constants from the modules
    # a run has imported, so the same derandomised examples need the same modules.
    args = [*command, "-p", PLUGIN]
    if progress is None:
        return subprocess.run(args, env=env, capture_output=capture, text=True, check=False)
    with tempfile.TemporaryDirectory(prefix="kinematics-progress-") as tmp:
        events, *outputs = (Path(tmp, name) for name in ("events.jsonl", "out", "err"))
        events.touch()
        with ExitStack() as files:
            out, err = (
                files.enter_context(path.open("w", encoding="utf-8")) if capture else None
                for path in outputs
            )
            child = subprocess.Popen(
                args, env={**env, PROGRESS_VARIABLE: str(events)}, stdout=out, stderr=err
            )
            _follow(child, events, progress)
        stdout, stderr = (path.read_text(encoding="utf-8") if capture else "" for path in outputs)
    return subprocess.CompletedProcess(args, child.returncode, stdout, stderr)


def _follow(child: subprocess.Popen[bytes], events: Path, progress: Progress) -> None:
    """Wait for the child, feeding its events to ``progress`` as they come."""
    with open(events, encoding="utf-8") as feed:
        pending = ""
        while True:
            ended = child.poll() is not None
            pending += feed.read()
            *complete, pending = pending.split("\n")
            for raw in complete:
                progress.event(json.loads(raw))
            if ended:
                break
            time.sleep(POLL_S)
    progress.close()
