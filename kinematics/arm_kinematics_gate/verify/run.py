"""``kinematics verify``: run the shipped checks on one arm and write its report and plots.

Bad input (a missing or broken MJCF, an unknown end effector, a malformed spec or one of
another arm) is refused with a typed error before the suite starts. Every file is written
atomically, the PNGs before the report that links them and the JSON summary
(:mod:`~arm_kinematics_gate.verify.summary`) after it, so an interrupted run leaves the
previous report whole.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.runner import bench_paths
from arm_kinematics_gate.config import SPEC_SUFFIX, ArmConfig
from arm_kinematics_gate.errors import ArgumentError
from arm_kinematics_gate.files import ensure_dir, write_atomic
from arm_kinematics_gate.model.diff import check_same_arm
from arm_kinematics_gate.model.spec_file import save_spec, spec_header
from arm_kinematics_gate.model.task import describe_task
from arm_kinematics_gate.progress import Progress
from arm_kinematics_gate.trajectory.cures import compared_paths
from arm_kinematics_gate.verify.junit import JUMP_PATH_PROPERTY, REGION_PATH_PROPERTY, Check
from arm_kinematics_gate.verify.plots import (
    chain_figure,
    jump_comparison_figure,
    png_bytes,
    recorded_path,
    sample_pose,
)
from arm_kinematics_gate.verify.report import Plot, VerifyRun, read_benchmark, render_verify_report
from arm_kinematics_gate.verify.suite import SuiteOptions, run_suite
from arm_kinematics_gate.verify.summary import run_summary


@dataclass(frozen=True)
class VerifyRequest:
    """What to verify and where to write the report.

    Attributes:
        arm: the arm: its reviewed spec (which names the MJCF and end effector), or an MJCF
            and end effector with ``extract_spec``.
        extract_spec: no reviewed spec: extract one into ``output_dir`` (as
            ``<stem>.extracted.kinematics.toml``) and gate against that, which only proves the
            extraction round trip (the report says so in its first line).
        options: hypothesis profile, pytest-xdist workers, ``-k`` selection.
        output_dir: folder of the report, its plots and an extracted spec.
        command: the command line that asked for it (the report's "Reproduce").
        progress: where to show the checks' progress while they run (a live bar when it is a
            terminal, else log lines), or None for no progress.
    """

    arm: ArmConfig
    extract_spec: bool = False
    options: SuiteOptions = field(default_factory=SuiteOptions)
    output_dir: Path = Path("reports")
    command: str = "kinematics verify"
    progress: IO[str] | None = None


@dataclass(frozen=True)
class VerifyOutcome:
    """A finished verification.

    Attributes:
        run: the run and its checks.
        report: the Markdown report written.
        plots: the PNGs written beside it.
    """

    run: VerifyRun
    report: Path
    plots: tuple[Path, ...]


def report_stem(mjcf: Path, arm: str = "") -> str:
    """``verify-<MJCF file stem>``, the base name of a report and its plots.

    The file stem, not the model name: Menagerie's two Lite 6 files share one model name. A
    second arm of the same file (named ``<MJCF stem>.<end effector>`` by ``init``) gets
    ``verify-<arm name>``, so the two arms' reports do not overwrite each other.
    """
    stem = arm if arm.startswith(f"{mjcf.stem}.") else mjcf.stem
    return "verify-" + re.sub(r"[^A-Za-z0-9._-]+", "_", stem)


def verify(request: VerifyRequest) -> VerifyOutcome:
    """Run the checks on one arm; write the report, its plots and (if asked) the spec.

    Raises:
        ArgumentError: no reviewed spec and no ``extract_spec``, or both.
        KinematicsError: other bad input (see :meth:`Arm.configured`, :func:`check_same_arm`),
            an unwritable output folder, or checks that could not run
            (:class:`~arm_kinematics_gate.errors.SuiteRunError`).
    """
    out = ensure_dir(request.output_dir)
    arm, gated = _gated_arm(request, out)
    assert gated.spec is not None  # the checks always run against a spec
    progress = None
    if request.progress is not None:
        progress = Progress(request.arm.name, request.progress, live=request.progress.isatty())
    suite = run_suite(arm=gated, options=request.options, progress=progress)
    run = VerifyRun(
        mjcf=arm.mjcf,
        spec=arm.spec,
        spec_path=gated.spec,
        spec_extracted=request.extract_spec,
        task=describe_task(gated.spec),
        options=request.options,
        suite=suite,
        reproduce=request.command,
    )
    stem = report_stem(arm.mjcf, request.arm.name)
    plots = _plots(arm, suite.result.checks, stem)
    for plot, png in plots:
        write_atomic(out / plot.file, png)
    report = out / f"{stem}.md"
    benchmark = read_benchmark(bench_paths(out, request.arm.name).markdown)
    write_atomic(report, render_verify_report(run, [p for p, _ in plots], benchmark))
    summary = run_summary(run, request.arm.name, report.name)
    write_atomic(out / f"{stem}.json", json.dumps(summary, indent=2) + "\n")
    return VerifyOutcome(run=run, report=report, plots=tuple(out / p.file for p, _ in plots))


def _gated_arm(request: VerifyRequest, out: Path) -> tuple[Arm, ArmConfig]:
    """The arm loaded, and the arm the checks run on, gated by its reviewed spec.

    Without one, ``extract_spec`` extracts it into ``out`` now (as
    ``<stem>.extracted.kinematics.toml``) and the checks run against that.

    Raises:
        ArgumentError: the arm has a reviewed spec and ``extract_spec`` asks for another, or
            it has none and ``extract_spec`` is not given.
    """
    config = request.arm
    if config.spec is None:
        # A broken MJCF or end effector is the first thing to fix: it is loaded before any refusal.
        arm = Arm.configured(config)
        if not request.extract_spec:
            raise ArgumentError(
                f"arm {config.name!r} has no reviewed spec: pass one, or --extract-spec to gate "
                "against a freshly extracted one (which only proves the extraction round trip)"
            )
        # ".extracted" keeps it from ever replacing a reviewed <stem>.kinematics.toml.
        spec_path = out / f"{arm.mjcf.stem}.extracted{SPEC_SUFFIX}"
        header = spec_header(arm.mjcf, arm.spec.end_effector)
        save_spec(arm.spec, spec_path, header=header, mjcf=arm.mjcf)
        return arm, ArmConfig(spec_path, name=config.name)
    if request.extract_spec:
        raise ArgumentError(
            "give a reviewed spec, or --extract-spec with an MJCF and --ee (not both)"
        )
    arm = Arm.configured(config)
    assert arm.reviewed is not None  # the config names a spec
    check_same_arm(arm.reviewed.spec, arm.spec, config.spec)
    return arm, config


def _plots(arm: Arm, checks: Sequence[Check], stem: str) -> list[tuple[Plot, bytes]]:
    """The report's PNGs: the chain, and the jump-test path (when a check recorded one).

    On the path a trajectory check followed (a task path, else the jump region's worst
    segment), position-only ikpy and the analytic solver holding one branch are solved beside
    ours (the check's own joint values), waypoint after waypoint, so the jump ours cures is
    seen: each method's largest step is marked.
    """
    chain = Plot(f"{stem}-chain.png", "ikpy chain at the middle of every joint range")
    plots = [(chain, png_bytes(chain_figure(arm, sample_pose(arm.spec))))]
    for name, title in (
        (JUMP_PATH_PROPERTY, "a task path"),
        (REGION_PATH_PROPERTY, "the jump region's worst segment"),
    ):
        if (path := recorded_path(checks, arm.spec.n_joints, name)) is not None:
            series = compared_paths(arm, arm.hand.forward(path)[:, :3, 3], ours=path)
            what = f"{title}: position-only ikpy, ours and the analytic branch held"
            figure = jump_comparison_figure(arm.spec, series, title)
            plot = Plot(f"{stem}-jump-path.png", f"joint values along {what}")
            return [*plots, (plot, png_bytes(figure))]
    return plots
