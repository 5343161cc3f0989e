"""Command line: ``kinematics <command>`` (also ``python -m kinematics``).

Commands: ``spec`` (extract the reviewed spec), ``verify`` (run the suite on an arm and write
its report), ``fk`` (end-effector pose of a joint vector), ``ik`` (joint vector for a position),
``trajectories`` (the wrist-jump cures side by side).

Every :class:`~kinematics.errors.KinematicsError` becomes one line on stderr and exit status 2,
and so does every argument error (argparse's usage block is replaced by one line naming
``--help``); no traceback reaches the user for bad input. ``verify`` exits 1 when a check
failed, ``ik`` exits 3 when the solver did not converge.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from kinematics import chapter, trajectory_report
from kinematics.arm import Arm
from kinematics.bench.compare import DEFAULT_THRESHOLD_PERCENT, compare_runs, render_comparison
from kinematics.bench.results import load_run
from kinematics.bench.runner import STORAGE_NAME, Mode, Timing, run_benchmarks
from kinematics.bench.storage import resolve_run
from kinematics.errors import KinematicsError
from kinematics.extract import extract_spec, load_model
from kinematics.files import write_atomic
from kinematics.ik import SolverName, Target, make_solver
from kinematics.output import ik_fields, ik_text, pose_fields, pose_text
from kinematics.spec import save_spec, spec_header, spec_to_toml
from kinematics.status import ExitStatus
from kinematics.suite import Profile, SuiteOptions
from kinematics.verify import VerifyRequest, verify

NEGATIVE_NUMBERS = "Write values like -1e-3 after a lone -- (argparse would read them as options)."


def one_line(text: str) -> str:
    """``text`` with line breaks and other control characters escaped as Python writes them.

    Error messages quote the user's input; a carriage return in an argument must not split
    the one error line in two.
    """
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode() for c in text)


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line, like every other error of the command."""

    def error(self, message: str) -> NoReturn:
        """Print ``PROG: error: MESSAGE (see PROG --help)`` and exit with status 2."""
        line = one_line(f"{self.prog}: error: {message} (see {self.prog} --help)")
        self.exit(ExitStatus.BAD_INPUT, line + "\n")


def _workers(text: str) -> str:
    """pytest-xdist's ``-n``: auto, logical, or a number of worker processes."""
    if text in ("auto", "logical") or (text.isdigit() and text.isascii()):
        return text
    raise argparse.ArgumentTypeError(f"expected auto, logical or a count, got {text!r}")


def _cmd_spec(args: argparse.Namespace) -> int:
    mjcf = Path(args.mjcf)
    spec = extract_spec(load_model(mjcf), args.ee, source=mjcf)
    header = spec_header(mjcf, args.ee)
    if args.output is None:
        sys.stdout.write(spec_to_toml(spec, header=header))
    else:
        save_spec(spec, args.output, header=header)
        print(
            f"wrote {args.output}: {spec.n_joints} joints {', '.join(spec.joint_names)} "
            f"-> {spec.end_effector_kind} {spec.end_effector!r}"
        )
    return ExitStatus.OK


def _cmd_verify(args: argparse.Namespace) -> int:
    request = VerifyRequest(
        mjcf=Path(args.mjcf),
        end_effector=args.ee,
        spec=None if args.spec is None else Path(args.spec),
        options=SuiteOptions(Profile(args.profile), args.workers, args.select),
        output_dir=Path(args.output_dir),
    )
    outcome = verify(request)
    run = outcome.run
    if run.spec_extracted:
        print(
            f"no --spec given: extracted the spec to {run.spec_path} and gated the MJCF against "
            "it; review it, commit it and pass it with --spec to gate later edits"
        )
    for check in run.suite.result.failed:
        print(f"FAILED {check.nodeid}: {(check.message.splitlines() or [''])[0]}")
    verdict = "PASSED" if run.status == ExitStatus.OK else "FAILED"
    print(f"{verdict} {request.mjcf.name} --ee {request.end_effector}: {run.suite.summary}")
    print(f"report: {outcome.report} (plots: {', '.join(p.name for p in outcome.plots)})")
    return run.status


def _cmd_fk(args: argparse.Namespace) -> int:
    arm = Arm.load(args.mjcf, args.ee)
    q = arm.spec.check_q(args.q, within_limits=not args.allow_out_of_range)
    fields = pose_fields(arm.spec, q, arm.mujoco.forward(q))
    sys.stdout.write(json.dumps(fields) + "\n" if args.json else pose_text(fields))
    return ExitStatus.OK


def _cmd_ik(args: argparse.Namespace) -> int:
    arm = Arm.load(args.mjcf, args.ee)
    params: dict[str, Any] = {
        name: value
        for name in ("tolerance", "max_iterations", "damping")
        if (value := getattr(args, name)) is not None
    }
    solver = make_solver(args.solver, arm, **params)
    target = Target(np.array([args.x, args.y, args.z]))
    result = solver.solve(target, args.seed)
    if args.json:
        print(json.dumps(ik_fields(result, target.position)))
    else:
        sys.stdout.write(ik_text(result, arm.spec))
    return ExitStatus.OK if result.converged else ExitStatus.NOT_CONVERGED


def _cmd_trajectories(args: argparse.Namespace) -> int:
    arm = Arm.load(args.mjcf, args.ee)
    sets = trajectory_report.path_sets(
        args.path[:3],
        args.path[3:],
        chapter.JUMP_PATH_POINTS,
        (args.box[:3], args.box[3:]),
        args.segments,
        np.random.default_rng(args.rng_seed),
    )
    rows = [
        trajectory_report.measure(arm, method, paths)
        for paths in sets
        for method in trajectory_report.methods()
    ]
    write_atomic(args.output, trajectory_report.render(arm, rows))
    print(f"wrote {args.output}")
    return ExitStatus.OK


def _count(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def _cmd_bench(args: argparse.Namespace) -> int:
    mode = Mode.QUICK if args.quick else Mode.FULL
    outcome = run_benchmarks(
        Path(args.output_dir), Timing.for_mode(mode), save=args.save, keyword=args.k
    )
    if outcome.status != 0:
        print(
            f"kinematics: benchmarks failed (pytest exit status {outcome.status}); "
            "no report written, nothing saved",
            file=sys.stderr,
        )
        return ExitStatus.FAILED
    for path in (outcome.markdown, outcome.json, outcome.chart, *outcome.saved):
        print(f"wrote {path}")
    return ExitStatus.OK


def _cmd_bench_compare(args: argparse.Namespace) -> int:
    storage = Path(args.output_dir) / STORAGE_NAME
    run_a, run_b = (load_run(resolve_run(ref, storage)) for ref in (args.run_a, args.run_b))
    comparison = compare_runs(run_a, run_b, args.threshold)
    sys.stdout.write(render_comparison(comparison))
    return ExitStatus.FAILED if comparison.regressions else ExitStatus.OK


def _add_bench_parser(commands: argparse._SubParsersAction[_Parser]) -> None:
    bench = commands.add_parser(
        "bench",
        help="time the IK solvers and FK back ends; compare saved runs",
        description="Run the pytest-benchmark suite (benchmarks/) and write benchmark.md, "
        "benchmark.json and benchmark.png into the output folder.",
    )
    bench.add_argument(
        "--quick", action="store_true", help="fewer rounds: a check in well under a minute"
    )
    bench.add_argument(
        "--save",
        metavar="NAME",
        help="also keep the run in OUTPUT_DIR/benchmarks (pytest-benchmark numbers every save)",
    )
    bench.add_argument(
        "--output-dir", default="reports", help="reports folder (default: %(default)s)"
    )
    bench.add_argument(
        "-k", metavar="EXPR", help="only benchmarks matching this pytest -k expression"
    )
    bench.set_defaults(handler=_cmd_bench)
    sub = bench.add_subparsers(metavar="SUBCOMMAND")
    compare = sub.add_parser(
        "compare",
        help="compare two runs by machine-independent ratios; exit 1 on a regression",
        description="Print two runs side by side with each row's median over its group's "
        "ikpy median and over MuJoCo FK's median (both from the same run), and exit 1 when a "
        "figure of RUN_B exceeds RUN_A's by more than the threshold.",
    )
    for name in ("run_a", "run_b"):
        compare.add_argument(
            name,
            metavar=name.upper(),
            help="a JSON file, or a saved run's number, name or stem (e.g. 3, baseline)",
        )
    compare.add_argument(
        "--threshold",
        type=float,
        default=DEFAULT_THRESHOLD_PERCENT,
        metavar="PERCENT",
        help="largest allowed increase of a figure (default: %(default)g %%)",
    )
    compare.add_argument(
        "--output-dir",
        # SUPPRESS: without the option here, `bench --output-dir DIR compare` keeps DIR.
        default=argparse.SUPPRESS,
        help="reports folder whose benchmarks/ holds the saved runs (default: reports)",
    )
    compare.set_defaults(handler=_cmd_bench_compare)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``kinematics`` command."""
    parser = _Parser(
        prog="kinematics",
        description="Kinematics verification for MuJoCo serial arms.",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    spec = commands.add_parser(
        "spec",
        help="extract the kinematic spec of an MJCF arm (to review and commit)",
        description="Extract the kinematic spec (frames, joint axes, ranges, tool and TCP) "
        "from the world to an end effector, as TOML.",
    )
    _arm_arguments(spec)
    spec.add_argument("-o", "--output", help="spec file to write (default: standard output)")
    spec.set_defaults(handler=_cmd_spec)

    check = commands.add_parser(
        "verify",
        help="run the verification suite on an arm and write its report",
        description="Run this project's pytest suite against an arm (the spec gate, the "
        "three-way FK agreement, IK and the other checks) and write "
        "OUTPUT_DIR/verify-<MJCF stem>.md with every check, its figures and plots. Exit "
        "status: 0 all checks passed, 1 a check failed, 2 bad input.",
    )
    _arm_arguments(check)
    check.add_argument(
        "--spec",
        help="reviewed spec to gate the MJCF against (default: extract one into OUTPUT_DIR "
        "and gate against that)",
    )
    check.add_argument(
        "--profile",
        choices=[p.value for p in Profile],
        default=Profile.CI.value,
        help="hypothesis profile: dev (fast), ci (default), thorough",
    )
    check.add_argument(
        "-n",
        dest="workers",
        type=_workers,
        metavar="N",
        help="run the suite in N pytest-xdist workers (auto: one per core)",
    )
    check.add_argument(
        "-k",
        dest="select",
        metavar="EXPR",
        help="run only the checks matching this pytest -k expression (the report says so)",
    )
    check.add_argument(
        "--output-dir",
        default="reports",
        help="folder of the report, its plots and an extracted spec (default: reports)",
    )
    check.set_defaults(handler=_cmd_verify)

    fk = commands.add_parser(
        "fk",
        help="end-effector pose of a joint vector (MuJoCo FK)",
        description="Print the end-effector pose for joint values Q (one per chain joint, "
        "base to tip, radians or metres).",
        epilog=NEGATIVE_NUMBERS,
    )
    _arm_arguments(fk)
    fk.add_argument("q", nargs="+", type=float, metavar="Q", help="joint values [rad or m]")
    fk.add_argument("--json", action="store_true", help="print JSON instead of text")
    fk.add_argument(
        "--allow-out-of-range",
        action="store_true",
        help="accept joint values outside the joint limits",
    )
    fk.set_defaults(handler=_cmd_fk)

    ik = commands.add_parser(
        "ik",
        help="joint vector that puts the end effector at a position",
        description="Solve inverse kinematics for an end-effector position; the result is "
        "judged by MuJoCo FK. Exit status 3 when the solver did not converge.",
        epilog=f"Give X Y Z before --seed, which takes every number after it. {NEGATIVE_NUMBERS}",
    )
    _arm_arguments(ik)
    # Three positionals, not nargs=3 with a tuple metavar, which Python 3.11's --help rejects.
    for axis in "xyz":
        ik.add_argument(axis, type=float, metavar=axis.upper(), help=f"target {axis} [m]")
    ik.add_argument(
        "--solver",
        default=SolverName.OURS.value,
        help=f"one of {', '.join(s.value for s in SolverName)} (default: ours)",
    )
    ik.add_argument("--seed", nargs="+", type=float, metavar="Q", help="starting joint values")
    ik.add_argument("--tolerance", type=float, help="position tolerance [m] (solver default)")
    ik.add_argument("--max-iterations", type=int, help="iteration limit (solver default)")
    ik.add_argument("--damping", type=float, help="DLS damping (dls solvers only)")
    ik.add_argument("--json", action="store_true", help="print JSON instead of text")
    ik.set_defaults(handler=_cmd_ik)

    traj = commands.add_parser(
        "trajectories",
        help="measure the wrist-jump cures side by side (Markdown report)",
        description="Solve straight paths with each cure for position-only IK jumps (ikpy "
        "position/pose/regularised, seeded DLS, our continuity mode) and tabulate joint jumps, "
        "TCP errors and success. Defaults are the CX4-A601C chapter path and box.",
    )
    _arm_arguments(traj)
    traj.add_argument("-o", "--output", default="reports/trajectories.md", help="report file")
    traj.add_argument(
        "--path",
        type=float,
        nargs=6,
        metavar="XYZ",
        default=[*chapter.JUMP_PATH_START, *chapter.JUMP_PATH_END],
        help="start and end of the reference path [m] (default: the chapter's)",
    )
    traj.add_argument(
        "--box",
        type=float,
        nargs=6,
        metavar="XYZ",
        default=[*chapter.WELL_CONDITIONED_LOWER, *chapter.WELL_CONDITIONED_UPPER],
        help="lower and upper corners of the random-segment box [m]",
    )
    traj.add_argument(
        "--segments",
        type=_count,
        default=20,
        help="random segments in the box (default 20; 0 for none)",
    )
    traj.add_argument("--rng-seed", type=int, default=0, help="seed of the segment generator")
    traj.set_defaults(handler=_cmd_trajectories)

    _add_bench_parser(commands)
    return parser


def _arm_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("mjcf", help="MJCF file of the arm")
    parser.add_argument(
        "--ee",
        required=True,
        help="end-effector site or body name (site:NAME / body:NAME when a name is both)",
    )


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (argparse exits on its own errors)."""
    args = build_parser().parse_args(argv)
    try:
        status: int = args.handler(args)
    except KinematicsError as exc:
        print(one_line(f"kinematics: error: {exc}"), file=sys.stderr)
        return ExitStatus.BAD_INPUT
    return status
