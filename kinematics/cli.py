"""Command line: ``kinematics <command>`` (also ``python -m kinematics``).

Every :class:`~kinematics.errors.KinematicsError` becomes one line on stderr and exit status 2;
no traceback reaches the user for bad input.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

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
from kinematics.spec import save_spec, spec_to_toml

EXIT_BAD_INPUT = 2


def spec_header(mjcf: Path, end_effector: str) -> str:
    """Comment block written at the top of a generated spec file."""
    return (
        f"Kinematic spec of {mjcf.name}, end effector {end_effector!r}.\n"
        "Generated from the compiled MuJoCo model; units are metres and radians, quaternions\n"
        "(w, x, y, z), every frame relative to its parent body. Regenerate after an intended\n"
        f"kinematic change with: kinematics spec <path>/{mjcf.name} --ee {end_effector} "
        "-o <this file>\n"
        "and review the diff before committing it."
    )


def _cmd_spec(args: argparse.Namespace) -> int:
    mjcf = Path(args.mjcf)
    spec = extract_spec(load_model(mjcf), args.ee)
    header = spec_header(mjcf, args.ee)
    if args.output is None:
        sys.stdout.write(spec_to_toml(spec, header=header))
    else:
        save_spec(spec, args.output, header=header)
        print(
            f"wrote {args.output}: {spec.n_joints} joints {', '.join(spec.joint_names)} "
            f"-> {spec.end_effector_kind} {spec.end_effector!r}"
        )
    return 0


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
    return 0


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
        return 1
    for path in (outcome.markdown, outcome.json, outcome.chart, *outcome.saved):
        print(f"wrote {path}")
    return 0


def _cmd_bench_compare(args: argparse.Namespace) -> int:
    storage = Path(args.output_dir) / STORAGE_NAME
    run_a, run_b = (load_run(resolve_run(ref, storage)) for ref in (args.run_a, args.run_b))
    comparison = compare_runs(run_a, run_b, args.threshold)
    sys.stdout.write(render_comparison(comparison))
    return 1 if comparison.regressions else 0


def _add_bench_parser(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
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
    parser = argparse.ArgumentParser(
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
    spec.add_argument("mjcf", help="MJCF file of the arm")
    spec.add_argument("--ee", required=True, help="end-effector site or body name")
    spec.add_argument("-o", "--output", help="spec file to write (default: standard output)")
    spec.set_defaults(handler=_cmd_spec)

    traj = commands.add_parser(
        "trajectories",
        help="measure the wrist-jump cures side by side (Markdown report)",
        description="Solve straight paths with each cure for position-only IK jumps (ikpy "
        "position/pose/regularised, seeded DLS, our continuity mode) and tabulate joint jumps, "
        "TCP errors and success. Defaults are the CX4-A601C chapter path and box.",
    )
    traj.add_argument("mjcf", help="MJCF file of the arm")
    traj.add_argument("--ee", required=True, help="end-effector site or body name")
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


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        status: int = args.handler(args)
    except KinematicsError as exc:
        print(f"kinematics: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return status
