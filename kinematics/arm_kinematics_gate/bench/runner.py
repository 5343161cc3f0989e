"""``kinematics bench``: run the pytest-benchmark suite on one arm and write the reports.

The suite shipped in :mod:`arm_kinematics_gate.bench.suite` is the only place anything is
measured; this module only builds its pytest command line (the arm, timing options, JSON output,
optional saving into pytest-benchmark's storage; hermetic from the host repository, see
:mod:`arm_kinematics_gate.child_run`) and turns the JSON into ``benchmark-<arm>.md`` and
``benchmark-<arm>.png``. Every report file is replaced atomically, and nothing is written
when a benchmark fails. The child runs on one CPU (where the system lets a process choose):
other processes then run on the other CPUs, and a row that starts a thread (EAIK's batched
call) has it on the same CPU in every run.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from enum import StrEnum
from pathlib import Path
from typing import Any

from arm_kinematics_gate.bench.chart import chart_png
from arm_kinematics_gate.bench.markdown import render_bench_report
from arm_kinematics_gate.bench.passes import check_passes, merge_passes
from arm_kinematics_gate.bench.results import parse_run
from arm_kinematics_gate.bench.storage import check_save_name, save_run
from arm_kinematics_gate.child_run import child_pytest_command, child_pytest_env
from arm_kinematics_gate.config import ArmConfig
from arm_kinematics_gate.errors import OutputError
from arm_kinematics_gate.files import ensure_dir, write_atomic
from arm_kinematics_gate.progress import Progress, run_watched

SUITE = Path(__file__).resolve().parent / "suite"
STORAGE_NAME = "benchmarks"


@dataclass(frozen=True)
class BenchPaths:
    """The files of one arm's benchmark report.

    Attributes:
        markdown: ``benchmark-<arm>.md``.
        json: ``benchmark-<arm>.json``, pytest-benchmark's own JSON.
        chart: ``benchmark-<arm>.png``.
    """

    markdown: Path
    json: Path
    chart: Path


def bench_paths(output_dir: Path, arm: str) -> BenchPaths:
    """Where the benchmark report of the arm named ``arm`` goes in ``output_dir``."""
    stem = output_dir / f"benchmark-{arm}"
    return BenchPaths(stem.with_suffix(".md"), stem.with_suffix(".json"), stem.with_suffix(".png"))


class Mode(StrEnum):
    """How long to measure."""

    QUICK = "quick"  # a sanity check of the figures: well under a minute
    FULL = "full"  # the committed report: stable medians, a few minutes


@dataclass(frozen=True)
class Timing:
    """pytest-benchmark's timing options.

    Attributes:
        min_rounds: rounds per benchmark at least, whatever they cost.
        max_time_s: time per benchmark to fill with rounds [s] (exceeded when min_rounds
            rounds take longer).
        min_time_s: time a round must last at least [s]; pytest-benchmark packs fast calls
            into rounds of several iterations to reach it, so microsecond calls are not
            dominated by the timer's own overhead.
        warmup: run one untimed round first (imports, caches, allocator).
        timer: the clock pytest-benchmark reads: the process's CPU time, so that the time the
            process waits for a core while other processes run is not counted (on a 2-core
            machine with 3-4 busy processes, a 2.5 ms batched hand FK reads 2.5 ms by CPU time
            and 10 ms by the wall clock).
        passes: child runs of the suite sharing the rounds and time above, >= 1
            (:mod:`arm_kinematics_gate.bench.passes`).
    """

    min_rounds: int
    max_time_s: float
    min_time_s: float
    warmup: bool = True
    timer: str = "time.process_time"
    passes: int = 1

    def __post_init__(self) -> None:
        check_passes(self.passes)

    @classmethod
    def for_mode(cls, mode: Mode) -> Timing:
        """The preset of a mode (quick: ~30 s, full: ~2 min on a 2-core machine)."""
        if mode is Mode.QUICK:
            return cls(min_rounds=5, max_time_s=0.3, min_time_s=1e-3)
        # 30 rounds give the median and quartiles of the slowest rows (ikpy over 50 targets,
        # ~1 s a round) a few percent of spread; 3 s fill the fast rows with thousands.
        # Three passes: the spread between processes is in the run (see bench.passes).
        return cls(min_rounds=30, max_time_s=3.0, min_time_s=1e-3, passes=3)

    def per_pass(self) -> Timing:
        """The timing of each pass: the run's rounds and time shared among its passes."""
        return replace(
            self,
            min_rounds=max(1, -(-self.min_rounds // self.passes)),
            max_time_s=self.max_time_s / self.passes,
            passes=1,
        )

    def pytest_args(self) -> list[str]:
        """The pytest-benchmark options for this timing."""
        args = [
            f"--benchmark-min-rounds={self.min_rounds}",
            f"--benchmark-max-time={self.max_time_s!r}",
            f"--benchmark-min-time={self.min_time_s!r}",
            f"--benchmark-timer={self.timer}",
        ]
        if self.warmup:
            # One iteration of warm-up = one round, however many iterations a round packs.
            args += ["--benchmark-warmup=on", "--benchmark-warmup-iterations=1"]
        return args


@dataclass(frozen=True)
class BenchOutcome:
    """What a benchmark run produced.

    Attributes:
        status: pytest's exit status (0: every benchmark passed its checks).
        markdown, json, chart: the files written (:class:`BenchPaths`), or None when the run
            failed.
        saved: runs added to the storage by ``--save`` (none when the run failed: a failed
            run's partial save is removed again).
    """

    status: int
    markdown: Path | None = None
    json: Path | None = None
    chart: Path | None = None
    saved: tuple[Path, ...] = ()


def pytest_command(
    arm: ArmConfig,
    json_path: Path,
    timing: Timing,
    ini_folder: Path,
    *,
    keyword: str | None = None,
    bench_pass: tuple[int, int] = (1, 1),
) -> list[str]:
    """The pytest invocation of one pass of a benchmark run.

    Args:
        arm: the arm to time.
        json_path: where pytest-benchmark writes its JSON.
        timing: timing options of the pass.
        ini_folder: a temporary folder for the child's own ini file.
        keyword: pytest ``-k`` expression selecting benchmarks, or None for all.
        bench_pass: (K, N): the pass is the K-th (from 1) of N.
    """
    command = [
        *child_pytest_command(SUITE, ini_folder, arm),
        f"--benchmark-json={json_path}",
        "--benchmark-columns=median,iqr,rounds,iterations,ops",
        # The rounds themselves, in a saved run too: bench compare judges from them.
        "--benchmark-save-data",
        *timing.pytest_args(),
        f"--bench-pass={bench_pass[0]}/{bench_pass[1]}",
    ]
    if keyword is not None:
        command += ["-k", keyword]
    return command


def run_benchmarks(
    arm: ArmConfig,
    output_dir: Path,
    timing: Timing,
    *,
    save: str | None = None,
    keyword: str | None = None,
    progress: Progress | None = None,
) -> BenchOutcome:
    """Run the benchmark suite on one arm and write its report files into ``output_dir``.

    With several passes (``timing.passes``) the suite runs that many times, one process each,
    sharing the timing's rounds and time, and the passes are merged into one run
    (:mod:`arm_kinematics_gate.bench.passes`). With ``progress`` the run's output is held and
    printed when it ends, so that it does not interleave with the progress shown.

    Args:
        arm: the arm to time (the report files are ``benchmark-<its name>.*``).
        output_dir: the reports folder (saved runs go to its ``benchmarks/`` subfolder).
        timing: timing options of the whole run (see :meth:`Timing.for_mode`).
        save: also keep the run in pytest-benchmark's storage under this name.
        keyword: run only the benchmarks matching this pytest ``-k`` expression.
        progress: where to show the benchmarks' progress (done / all, the row being timed).

    Raises:
        BenchmarkOptionError: a ``save`` name that is not a portable file name.
        OutputError: the output folder cannot be written.
    """
    if save is not None:
        check_save_name(save)
    output_dir = ensure_dir(output_dir.resolve())
    paths = bench_paths(output_dir, arm.name)
    try:
        tmp = Path(tempfile.mkdtemp(dir=output_dir, prefix=".bench-"))
    except OSError as exc:
        raise OutputError(output_dir, exc.strerror or str(exc)) from None
    try:
        documents = _run_passes(arm, timing, tmp, keyword, progress)
        if isinstance(documents, int):
            # Nothing of a failed run is written or saved: it must not be compared.
            return BenchOutcome(documents)
        document = merge_passes(documents)
        run = parse_run(document, str(paths.json))
        saved = () if save is None else (save_run(output_dir / STORAGE_NAME, save, document),)
        write_atomic(paths.markdown, render_bench_report(run, json_name=paths.json.name))
        write_atomic(paths.chart, chart_png(run))
        write_atomic(paths.json, json.dumps(document, ensure_ascii=True, indent=4))
        return BenchOutcome(0, paths.markdown, paths.json, paths.chart, saved)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _run_passes(
    arm: ArmConfig, timing: Timing, tmp: Path, keyword: str | None, progress: Progress | None
) -> list[dict[str, Any]] | int:
    """Each pass's pytest-benchmark document, in order, or the exit status of a failed pass."""
    documents = []
    passes = timing.passes
    for k in range(1, passes + 1):
        if progress is not None and passes > 1:
            progress.restart(f"{arm.name} benchmarks, pass {k} of {passes}")
        raw = tmp / f"pass-{k}.json"
        command = pytest_command(
            arm, raw, timing.per_pass(), tmp, keyword=keyword, bench_pass=(k, passes)
        )
        with _on_one_cpu():
            child = run_watched(command, child_pytest_env(), progress, capture=progress is not None)
        # Held while the progress showed: printed now (empty when not held).
        sys.stdout.write(child.stdout or "")
        sys.stderr.write(child.stderr or "")
        if child.returncode != 0:
            return child.returncode
        documents.append(json.loads(raw.read_text(encoding="utf-8")))
    return documents


@contextmanager
def _on_one_cpu() -> Iterator[None]:
    """This thread, and so the child it starts, on the last CPU it may use; restored after."""
    if not hasattr(os, "sched_setaffinity"):
        yield
        return
    allowed = os.sched_getaffinity(0)
    # Unpinned, EAIK's batched call over 50 poses took 4.8 or 7.1 us of CPU per pose from run
    # to run on a busy 2-core machine, depending on where its worker thread ran; pinned 5.1-5.2.
    os.sched_setaffinity(0, {max(allowed)})
    try:
        yield
    finally:
        os.sched_setaffinity(0, allowed)
