"""``kinematics verify``: run the shipped checks on one arm and write its report and plots.

Bad input (a missing or broken MJCF, an unknown end effector, a malformed spec or one of
another arm) is refused with a typed error before the suite starts. Every file is written
atomically, the PNGs before the report that links them, so an interrupted run leaves the
previous report whole.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.runner import bench_paths
from arm_kinematics_gate.child_run import ArmOptions
from arm_kinematics_gate.config import SPEC_SUFFIX, ArmCase, resolve
from arm_kinematics_gate.errors import ConfigError
from arm_kinematics_gate.files import ensure_dir, write_atomic
from arm_kinematics_gate.model.diff import check_same_arm
from arm_kinematics_gate.model.spec_file import save_spec, spec_header
from arm_kinematics_gate.model.task import describe_task
from arm_kinematics_gate.verify.plots import (
    chain_figure,
    joint_path_figure,
    png_bytes,
    recorded_path,
    sample_pose,
)
from arm_kinematics_gate.verify.report import Plot, VerifyRun, read_benchmark, render_verify_report
from arm_kinematics_gate.verify.suite import SuiteOptions, run_suite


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
    """

    arm: ArmCase
    extract_spec: bool = False
    options: SuiteOptions = field(default_factory=SuiteOptions)
    output_dir: Path = Path("reports")
    command: str = "kinematics verify"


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


def report_stem(mjcf: Path) -> str:
    """``verify-<MJCF file stem>``, the base name of a report and its plots.

    The file stem, not the model name: Menagerie's two Lite 6 files share one model name.
    """
    return "verify-" + re.sub(r"[^A-Za-z0-9._-]+", "_", mjcf.stem)


def verify(request: VerifyRequest) -> VerifyOutcome:
    """Run the checks on one arm; write the report, its plots and (if asked) the spec.

    Raises:
        ConfigError: no reviewed spec and no ``extract_spec`` (or both), or no MJCF / end
            effector to extract from.
        KinematicsError: other bad input (see :meth:`Arm.load`, :func:`read_spec_file`,
            :func:`check_same_arm`), an unwritable output folder, or checks that could not
            run (:class:`~arm_kinematics_gate.errors.SuiteRunError`).
    """
    case = request.arm
    if request.extract_spec == (case.spec is not None):
        if case.spec is None and case.mjcf is not None and case.end_effector is not None:
            # A broken MJCF or end effector is the first thing to fix: say that first.
            Arm.load(case.mjcf, case.end_effector)
        raise ConfigError(
            case.spec or case.mjcf or Path("."),
            "spec",
            "give a reviewed spec, or --extract-spec with an MJCF and --ee (not both)"
            if request.extract_spec
            else f"arm {case.name!r} has no reviewed spec: pass one, or --extract-spec to gate "
            "against a freshly extracted one (which only proves the extraction round trip)",
        )
    out = ensure_dir(request.output_dir)
    if case.spec is None:
        if case.mjcf is None or case.end_effector is None:
            raise ConfigError(
                case.mjcf or Path("."), "arm", "--extract-spec needs an MJCF and --ee"
            )
        arm = Arm.load(case.mjcf, case.end_effector)
        # ".extracted" keeps it from ever replacing a reviewed <stem>.kinematics.toml.
        spec_path = out / f"{case.mjcf.stem}.extracted{SPEC_SUFFIX}"
        header = spec_header(case.mjcf, case.end_effector)
        save_spec(arm.spec, spec_path, header=header, mjcf=case.mjcf)
        mjcf, options = case.mjcf, ArmOptions(spec_path)
    else:
        resolved = resolve(case)
        assert resolved.spec_file is not None  # the case names a spec
        arm = Arm.load(resolved.mjcf, resolved.end_effector)
        spec_path = case.spec
        check_same_arm(resolved.spec_file.spec, arm.spec, spec_path)
        mjcf, options = resolved.mjcf, ArmOptions(spec_path, case.mjcf, case.end_effector)
    stem = report_stem(mjcf)
    suite = run_suite(arm=options, options=request.options)
    run = VerifyRun(
        mjcf=mjcf,
        spec=arm.spec,
        spec_path=spec_path,
        spec_extracted=request.extract_spec,
        task=describe_task(spec_path),
        options=request.options,
        suite=suite,
        reproduce=request.command,
    )
    plots = [
        (
            Plot(f"{stem}-chain.png", "ikpy chain at the middle of every joint range"),
            png_bytes(chain_figure(arm, sample_pose(arm.spec))),
        )
    ]
    path = recorded_path(suite.result.checks, arm.spec.n_joints)
    if path is not None:
        plots.append(
            (
                Plot(f"{stem}-jump-path.png", "joint values along the jump-test path"),
                png_bytes(joint_path_figure(path, arm.spec)),
            )
        )
    for plot, png in plots:
        write_atomic(out / plot.file, png)
    report = out / f"{stem}.md"
    benchmark = read_benchmark(bench_paths(out, case.name).markdown)
    write_atomic(report, render_verify_report(run, [p for p, _ in plots], benchmark))
    return VerifyOutcome(run=run, report=report, plots=tuple(out / p.file for p, _ in plots))
