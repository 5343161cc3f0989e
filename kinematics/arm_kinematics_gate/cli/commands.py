"""What each ``kinematics`` command does, once its arguments are parsed.

Each function takes the parsed arguments and returns the exit status (:class:`ExitStatus`);
bad input raises a :class:`~arm_kinematics_gate.errors.KinematicsError`, which
:func:`arm_kinematics_gate.cli.main.main` turns into one line on stderr and status 2.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path
from typing import Any

import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.compare import compare_runs, render_comparison
from arm_kinematics_gate.bench.joints import render_joints
from arm_kinematics_gate.bench.results import load_run
from arm_kinematics_gate.bench.runner import STORAGE_NAME, Mode, Timing, run_benchmarks
from arm_kinematics_gate.bench.storage import resolve_run
from arm_kinematics_gate.checks.profiles import Profile
from arm_kinematics_gate.cli.arms import arm_config, arm_configs, load_arm, pyproject_arms
from arm_kinematics_gate.cli.output import (
    ik_all_fields,
    ik_all_text,
    ik_fields,
    ik_orientation,
    ik_text,
    pose_fields,
    pose_text,
)
from arm_kinematics_gate.config import SPEC_SUFFIX, ArmConfig, add_spec_to_pyproject
from arm_kinematics_gate.errors import (
    ArgumentError,
    ExistingSpecError,
    NoDecompositionError,
    SolverParameterError,
)
from arm_kinematics_gate.files import write_atomic
from arm_kinematics_gate.ik import AnalyticSolver, SolverName, Target, make_solver
from arm_kinematics_gate.model.extract import extract_spec, load_model
from arm_kinematics_gate.model.gate import mismatch_report
from arm_kinematics_gate.model.spec_file import (
    kept_twin,
    save_spec,
    spec_header,
    spec_to_toml,
)
from arm_kinematics_gate.model.task import find_task
from arm_kinematics_gate.model.twin import TwinFields
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.status import ExitStatus
from arm_kinematics_gate.table import PYPROJECT
from arm_kinematics_gate.trajectory import cures
from arm_kinematics_gate.verify.run import VerifyRequest, verify
from arm_kinematics_gate.verify.suite import SuiteOptions


def cmd_spec(args: argparse.Namespace) -> int:
    """``kinematics spec``: print or write the extracted spec of an arm, or check it."""
    if args.check:
        return _check_specs(args)
    arm = load_arm(args)
    mjcf, spec = arm.mjcf, arm.spec
    header = spec_header(mjcf, spec.end_effector)
    if args.output is None:
        sys.stdout.write(spec_to_toml(spec, header=header))
    else:
        twin = kept_twin(args.output)
        save_spec(spec, args.output, header=header, mjcf=mjcf, twin=twin)
        print(f"wrote {args.output}: {_chain(spec)}{_kept(twin)}")
    return ExitStatus.OK


def cmd_init(args: argparse.Namespace) -> int:
    """``kinematics init``: write the arm's spec beside its MJCF and list it in pyproject.toml."""
    mjcf = Path(args.mjcf)
    spec = extract_spec(load_model(mjcf), args.ee, source=mjcf)
    path = mjcf.with_name(mjcf.stem + SPEC_SUFFIX)
    if path.exists() and not args.force:
        raise ExistingSpecError(path)
    twin = kept_twin(path)
    save_spec(spec, path, header=spec_header(mjcf, args.ee), mjcf=mjcf, twin=twin)
    print(f"wrote {path}: {_chain(spec)}{_kept(twin)}")
    pyproject = Path(PYPROJECT)
    if add_spec_to_pyproject(pyproject, path):
        print(f"listed it in [tool.kinematics] specs of {pyproject}")
    else:
        print(f"{pyproject} lists it already")
    print("review and commit both; `pytest` now runs the arm checks on it")
    return ExitStatus.OK


def _check_specs(args: argparse.Namespace) -> int:
    """``kinematics spec --check``: exit 1 when an MJCF lost its reviewed spec's kinematics."""
    status = ExitStatus.OK
    for config in arm_configs(args):
        if config.spec is None:
            raise ArgumentError(
                "--check needs the reviewed spec: give its spec file as ARM, or --spec SPEC"
            )
        arm = Arm.configured(config)
        reviewed = arm.reviewed
        assert reviewed is not None  # the config names a spec
        report = mismatch_report(reviewed.spec, arm.spec, spec_path=reviewed.path, mjcf=arm.mjcf)
        if report is None:
            print(f"ok {reviewed.path}: {arm.mjcf} has its kinematics ({_chain(arm.spec)})")
        else:
            print(report)
            status = ExitStatus.FAILED
    return status


def cmd_verify(args: argparse.Namespace) -> int:
    """``kinematics verify``: run the checks on each arm named and write its report."""
    options = SuiteOptions(Profile(args.profile), args.workers, args.select)
    status = ExitStatus.OK
    for config in arm_configs(args):
        request = VerifyRequest(
            arm=config,
            extract_spec=args.extract_spec,
            options=options,
            output_dir=Path(args.output_dir),
            command=shlex.join(["kinematics", *sys.argv[1:]]),
        )
        outcome = verify(request)
        run = outcome.run
        if run.spec_extracted:
            print(
                f"--extract-spec: extracted the spec to {run.spec_path} and gated the MJCF "
                "against it (this proves only the extraction round trip); review and commit it "
                "with `kinematics init` to gate later edits"
            )
        for check in run.suite.result.failed:
            print(f"FAILED {check.nodeid}: {(check.message.splitlines() or [''])[0]}")
        verdict = "PASSED" if run.status == ExitStatus.OK else "FAILED"
        print(f"{verdict} {config.name} ({run.mjcf.name}): {run.suite.summary}")
        print(f"report: {outcome.report} (plots: {', '.join(p.name for p in outcome.plots)})")
        status = max(status, ExitStatus(run.status))
    return status


def cmd_fk(args: argparse.Namespace) -> int:
    """``kinematics fk``: the end-effector pose of a joint vector (MuJoCo FK)."""
    arm = load_arm(args)
    q = arm.spec.check_q(args.q, within_limits=not args.allow_out_of_range)
    fields = pose_fields(arm.spec, q, arm.mujoco.forward(q))
    sys.stdout.write(json.dumps(fields) + "\n" if args.json else pose_text(fields))
    return ExitStatus.OK


def cmd_ik(args: argparse.Namespace) -> int:
    """``kinematics ik``: solve for a position or pose; exit 3 when nothing converged."""
    arm = load_arm(args)
    params: dict[str, Any] = {
        name: value
        for name in ("tolerance", "orientation_tolerance", "max_iterations", "damping")
        if (value := getattr(args, name)) is not None
    }
    if args.lock:
        params["lock"] = dict(args.lock)
    target = Target(np.array([args.x, args.y, args.z]), ik_orientation(args.quat, args.rpy))
    name = args.solver or _default_ik_solver(arm, target, args)
    solver = make_solver(name, arm, **params)
    if args.all:
        if not isinstance(solver, AnalyticSolver):
            raise SolverParameterError(
                name, "all", True, "only the analytic solver lists every branch of a pose"
            )
        solutions = solver.solve_all(target)
        if args.json:
            print(json.dumps(ik_all_fields(solutions)))
        else:
            sys.stdout.write(ik_all_text(solutions, arm.spec))
        return ExitStatus.OK if solutions.converged else ExitStatus.NOT_CONVERGED
    result = solver.solve(target, args.seed)
    if args.json:
        print(json.dumps(ik_fields(result, target)))
    else:
        sys.stdout.write(ik_text(result, arm.spec))
    return ExitStatus.OK if result.converged else ExitStatus.NOT_CONVERGED


def _default_ik_solver(arm: Arm, target: Target, args: argparse.Namespace) -> SolverName:
    """The ``ik`` solver when --solver is not given.

    analytic for a pose on an arm with a known decomposition, or when --lock or --all ask for
    it (so that a refusal says why); ours otherwise.
    """
    if target.rotation is None:
        return SolverName.OURS
    if args.lock or args.all:
        return SolverName.ANALYTIC
    try:
        AnalyticSolver(arm)
    except NoDecompositionError:
        return SolverName.OURS
    return SolverName.ANALYTIC


def cmd_trajectories(args: argparse.Namespace) -> int:
    """``kinematics trajectories``: the wrist-jump cures side by side."""
    config = arm_config(args)
    arm = Arm.configured(config)
    table = None if config.spec is None else find_task(config.spec)
    path, box = args.path, args.box
    if path is None and table is not None and table.paths:
        path = [*table.paths[0].start, *table.paths[0].end]
    if box is None and table is not None and table.regions:
        box = [*table.regions[0].lower, *table.regions[0].upper]
    needs = [("--path", path)] + ([("--box", box)] if args.segments else [])
    if any(value is None for _, value in needs):
        missing = " and ".join(name for name, value in needs if value is None)
        raise ArgumentError(f"give {missing}: the arm's task table has none")
    assert path is not None  # checked above
    sets = cures.path_sets(
        path[:3],
        path[3:],
        args.points,
        None if box is None else (box[:3], box[3:]),
        args.segments,
        np.random.default_rng(args.rng_seed),
    )
    rows = [cures.measure(arm, method, paths) for paths in sets for method in cures.methods()]
    write_atomic(args.output, cures.render_cures(arm, rows))
    print(f"wrote {args.output}")
    return ExitStatus.OK


def cmd_bench(args: argparse.Namespace) -> int:
    """``kinematics bench``: run the benchmark suite on each arm named and write its reports."""
    timing = Timing.for_mode(Mode.QUICK if args.quick else Mode.FULL)
    named = ArmConfig.from_options(
        None if args.spec is None else Path(args.spec),
        None if args.mjcf is None else Path(args.mjcf),
        args.ee,
    )
    # With no spec nothing is gated: the benchmarks only need the chain (no task table).
    configs = [named] if named is not None else pyproject_arms(Path(PYPROJECT))
    for config in configs:
        outcome = run_benchmarks(
            config, Path(args.output_dir), timing, save=args.save, keyword=args.k
        )
        if outcome.status != 0:
            print(
                f"kinematics: benchmarks of {config.name} failed (pytest exit status "
                f"{outcome.status}); no report written, nothing saved",
                file=sys.stderr,
            )
            return ExitStatus.FAILED
        for path in (outcome.markdown, outcome.json, outcome.chart, *outcome.saved):
            print(f"wrote {path}")
    return ExitStatus.OK


def cmd_bench_compare(args: argparse.Namespace) -> int:
    """``kinematics bench compare``: compare two runs; exit 1 on a regression."""
    storage = Path(args.output_dir) / STORAGE_NAME
    run_a, run_b = (load_run(resolve_run(ref, storage)) for ref in (args.run_a, args.run_b))
    comparison = compare_runs(run_a, run_b, args.threshold)
    sys.stdout.write(render_comparison(comparison))
    return ExitStatus.FAILED if comparison.regressions else ExitStatus.OK


def cmd_bench_joints(args: argparse.Namespace) -> int:
    """``kinematics bench joints``: time per target against the number of joints."""
    storage = Path(args.output_dir) / STORAGE_NAME
    table = render_joints([load_run(resolve_run(ref, storage)) for ref in args.runs])
    sys.stdout.write(table)
    if args.output is not None:
        write_atomic(args.output, table)
        print(f"wrote {args.output}")
    return ExitStatus.OK


def _kept(twin: TwinFields | None) -> str:
    """What a regenerated spec kept of the file it replaced."""
    return "" if twin is None else f"; kept its URDF twin (urdf = {twin.urdf!r})"


def _chain(spec: KinematicSpec) -> str:
    return (
        f"{spec.n_joints} joints {', '.join(spec.joint_names)} -> {spec.end_effector_kind} "
        f"{spec.end_effector!r}"
    )
