"""The ``bench`` commands: time the IK solvers and FK back ends on an arm, compare saved runs.

``bench`` runs the shipped pytest-benchmark suite on each arm named (``--spec``, or ``--mjcf``
with ``--ee``; neither: every arm of ``./pyproject.toml``) and writes its reports; ``bench
compare A B`` puts two runs side by side by each row's time over the reference workload
timed next to it (exit 1 on a significant regression); ``bench joints RUN...`` tabulates time
per target against the number of joints.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path
from typing import Any

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.compare import (
    DEFAULT_THRESHOLD_PERCENT,
    compare_runs,
    render_comparison,
)
from arm_kinematics_gate.bench.joints import render_joints
from arm_kinematics_gate.bench.results import load_run
from arm_kinematics_gate.bench.runner import STORAGE_NAME, Mode, Timing, run_benchmarks
from arm_kinematics_gate.bench.storage import resolve_run
from arm_kinematics_gate.bench.suite.slowdown import VARIABLE, Slowdown
from arm_kinematics_gate.cli.arms import pyproject_arms
from arm_kinematics_gate.cli.verify_cmd import add_quiet_option
from arm_kinematics_gate.config import ArmConfig
from arm_kinematics_gate.files import write_atomic
from arm_kinematics_gate.progress import Progress
from arm_kinematics_gate.status import ExitStatus
from arm_kinematics_gate.table import PYPROJECT


def add_parsers(subcommands: Any) -> None:
    """Add ``bench``, ``bench compare`` and ``bench joints`` to the ``kinematics`` parser."""
    bench = subcommands.add_parser(
        "bench",
        help="time the IK solvers and FK back ends on an arm; compare saved runs",
        description="Run the shipped pytest-benchmark suite on an arm (FK-sampled targets, "
        "and its task targets when it has a task table) and write benchmark-<arm>.md, "
        "benchmark-<arm>.json and benchmark-<arm>.png into the output folder. The arm: --spec "
        "SPEC, or --mjcf MJCF --ee NAME (no spec: FK-sampled targets only); neither: every "
        "arm of [tool.kinematics] specs in ./pyproject.toml.",
    )
    # Options, not a positional ARM, which would swallow the word `compare`; the same three
    # options the pytest plugin takes.
    bench.add_argument(
        "--spec",
        type=Path,
        help="reviewed spec file of the arm (it names its MJCF and end effector; default: "
        "every arm of ./pyproject.toml)",
    )
    bench.add_argument(
        "--mjcf", type=Path, help="the MJCF file (with --ee, or overriding the one the spec names)"
    )
    bench.add_argument("--ee", help="the end effector (with --mjcf, or overriding the spec's)")
    bench.add_argument(
        "--quick", action="store_true", help="fewer rounds: a check in well under a minute"
    )
    bench.add_argument(
        "--passes",
        type=int,
        metavar="N",
        help="time the suite in N processes one after the other, sharing the rounds, so "
        "that the spread between processes is in the run (default: 3, --quick 1)",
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
    add_quiet_option(bench, "benchmark")
    bench.set_defaults(handler=cmd_bench)
    sub = bench.add_subparsers(metavar="SUBCOMMAND")
    _add_compare(sub)
    _add_joints(sub)


def _add_compare(sub: Any) -> None:
    compare = sub.add_parser(
        "compare",
        help="compare two runs by each row's time over the reference timed next to it; exit 1 "
        "on a regression",
        description="Print two runs side by side with each row's median over the reference "
        "workload timed next to it in the same run, the change from RUN_A to RUN_B with its "
        "95 % bootstrap interval over both runs' rounds, and a verdict per row; warn when the "
        "runs differ in library versions or ran on a busy machine. Exit 1 when a row's change "
        "is significant (its interval above zero) and larger than the threshold.",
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
        help="smallest increase of a row that is a regression (default: %(default)g %%)",
    )
    _add_saved_runs_dir(compare)
    compare.set_defaults(handler=cmd_bench_compare)


def _add_joints(sub: Any) -> None:
    joints = sub.add_parser(
        "joints",
        help="time per target against the number of joints, from the runs of several arms",
        description="Tabulate each solver's median time per target (the throughput batch, "
        "else the sampled set), its success and its ratio to the run's MuJoCo FK, one column "
        "per run, fewest joints first.",
    )
    joints.add_argument(
        "runs",
        nargs="+",
        metavar="RUN",
        help="JSON files (benchmark-<arm>.json), or saved runs' numbers, names or stems",
    )
    joints.add_argument(
        "-o", "--output", help="also write the table to this Markdown file (default: print only)"
    )
    _add_saved_runs_dir(joints)
    joints.set_defaults(handler=cmd_bench_joints)


def _add_saved_runs_dir(parser: argparse.ArgumentParser) -> None:
    """``--output-dir`` of a bench subcommand that reads the saved runs."""
    parser.add_argument(
        "--output-dir",
        # SUPPRESS: without the option here, `bench --output-dir DIR compare` keeps DIR.
        default=argparse.SUPPRESS,
        help="reports folder whose benchmarks/ holds the saved runs (default: reports)",
    )


def cmd_bench(args: argparse.Namespace) -> int:
    """``kinematics bench``: run the benchmark suite on each arm named and write its reports."""
    timing = Timing.for_mode(Mode.QUICK if args.quick else Mode.FULL)
    if args.passes is not None:
        timing = dataclasses.replace(timing, passes=args.passes)
    if VARIABLE in os.environ:
        # Checked here too, so that a bad value is one line and exit 2, not a failed child run.
        Slowdown.parse(os.environ[VARIABLE])
    named = ArmConfig.from_options(args.spec, args.mjcf, args.ee)
    # With no spec nothing is gated: the benchmarks only need the chain (no task table).
    configs = [named] if named is not None else pyproject_arms(Path(PYPROJECT))
    for config in configs:
        # Bad input (a missing file, an unknown end effector) is one line and exit 2 here,
        # not an error in every benchmark of the child run.
        Arm.configured(config)
        progress = None
        if not args.quiet:
            progress = Progress(f"{config.name} benchmarks", sys.stderr, live=sys.stderr.isatty())
        outcome = run_benchmarks(
            config, Path(args.output_dir), timing, save=args.save, keyword=args.k, progress=progress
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
