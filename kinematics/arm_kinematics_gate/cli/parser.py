"""The argument parser of the ``kinematics`` command: every subcommand and its options.

Argument errors are one line naming ``--help`` and exit status 2, like every other error of
the command (argparse's usage block would hide the message in a terminal log).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import NoReturn

from arm_kinematics_gate.bench.compare import DEFAULT_THRESHOLD_PERCENT
from arm_kinematics_gate.checks.profiles import Profile
from arm_kinematics_gate.cli import commands, readers_cmd
from arm_kinematics_gate.ik import PeerName, SolverName
from arm_kinematics_gate.status import ExitStatus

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


def _lock(text: str) -> tuple[str, float]:
    """``--lock NAME=VALUE``: a joint name and the value [rad] it is held at."""
    name, sep, value = text.partition("=")
    if not (sep and name):
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    try:
        return name, float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected NAME=VALUE with a number, got {text!r}"
        ) from None


def _count(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def _add_bench_parser(subcommands: argparse._SubParsersAction[_Parser]) -> None:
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
        help="reviewed spec file of the arm (it names its MJCF and end effector; default: "
        "every arm of ./pyproject.toml)",
    )
    bench.add_argument(
        "--mjcf", help="the MJCF file (with --ee, or overriding the one the spec names)"
    )
    bench.add_argument("--ee", help="the end effector (with --mjcf, or overriding the spec's)")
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
    bench.set_defaults(handler=commands.cmd_bench)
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
    _add_saved_runs_dir(compare)
    compare.set_defaults(handler=commands.cmd_bench_compare)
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
    joints.set_defaults(handler=commands.cmd_bench_joints)


def _add_saved_runs_dir(parser: argparse.ArgumentParser) -> None:
    """``--output-dir`` of a bench subcommand that reads the saved runs."""
    parser.add_argument(
        "--output-dir",
        # SUPPRESS: without the option here, `bench --output-dir DIR compare` keeps DIR.
        default=argparse.SUPPRESS,
        help="reports folder whose benchmarks/ holds the saved runs (default: reports)",
    )


def _add_spec_parser(subcommands: argparse._SubParsersAction[_Parser]) -> None:
    spec = subcommands.add_parser(
        "spec",
        help="extract the kinematic spec of an arm (to review and commit), or check it",
        description="Extract the kinematic spec (frames, joint axes, ranges, tool and TCP) "
        "from the world to an end effector, as canonical TOML: the same kinematics always give "
        "the same text. With --check, compare the MJCF with its reviewed spec instead, by "
        "meaning (an equivalent rewrite of the MJCF passes); without ARM, every arm of "
        "[tool.kinematics] specs in ./pyproject.toml (the pre-commit hook's use). Exit status: "
        "0 the MJCF has the spec's kinematics, 1 it does not (the changes are printed), 2 bad "
        "input.",
        usage="%(prog)s ARM [--ee NAME] [-o OUTPUT]\n"
        "       %(prog)s --check [ARM] [--spec SPEC] [--ee NAME]",
    )
    _arm_arguments(spec, optional=True)
    spec.add_argument("-o", "--output", help="spec file to write (default: standard output)")
    spec.add_argument(
        "--check",
        action="store_true",
        help="check the MJCF against its reviewed spec instead of extracting one",
    )
    spec.add_argument(
        "--spec",
        help="with --check and ARM an MJCF file: the reviewed spec to check it against",
    )
    spec.set_defaults(handler=_spec_handler(spec))


def _spec_usage_problem(args: argparse.Namespace) -> str | None:
    """What is wrong with a ``spec`` command line's combination of arguments, if anything."""
    if not args.check:
        if args.arm is None:
            return "extracting a spec needs ARM (or give --check)"
        if args.spec is not None:
            return "--spec goes with --check"
        return None
    if args.output is not None:
        return "--check writes nothing; -o goes without it"
    return None


def _spec_handler(parser: argparse.ArgumentParser) -> Callable[[argparse.Namespace], int]:
    """``cmd_spec`` behind the checks argparse cannot express (which arguments go together)."""

    def handle(args: argparse.Namespace) -> int:
        problem = _spec_usage_problem(args)
        if problem is not None:
            parser.error(problem)
        return commands.cmd_spec(args)

    return handle


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``kinematics`` command."""
    parser = _Parser(
        prog="kinematics",
        description="Kinematics verification for MuJoCo serial arms.",
    )
    subcommands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    _add_spec_parser(subcommands)

    init = subcommands.add_parser(
        "init",
        help="gate an arm in this repository: write its spec and configure pytest",
        description="Extract the kinematic spec of MJCF to <MJCF folder>/<MJCF stem>"
        ".kinematics.toml (it names the MJCF and the end effector) and list it in "
        "[tool.kinematics] specs of ./pyproject.toml (created if missing; nothing else in it "
        "changes). Then `pytest` runs the arm checks on it. Review and commit both files.",
    )
    init.add_argument("mjcf", metavar="MJCF", help="MJCF file of the arm")
    init.add_argument(
        "--ee",
        required=True,
        help="end-effector site or body name (site:NAME / body:NAME when a name is both)",
    )
    init.add_argument(
        "--force",
        action="store_true",
        help="replace an existing spec file (after an intended kinematic change)",
    )
    init.set_defaults(handler=commands.cmd_init)

    check = subcommands.add_parser(
        "verify",
        help="run the shipped checks on an arm and write its report",
        description="Run the arm checks (the spec gate, the three-way FK agreement, IK, "
        "trajectories, the task table) on an arm in a child pytest and write "
        "OUTPUT_DIR/verify-<MJCF stem>.md with every check, its figures and plots. Without "
        "ARM: every arm of [tool.kinematics] specs in ./pyproject.toml. Exit status: 0 all "
        "checks passed, 1 a check failed, 2 bad input.",
    )
    _arm_arguments(check, optional=True)
    gate = check.add_mutually_exclusive_group()
    gate.add_argument("--spec", help="the reviewed spec to gate an MJCF given as ARM against")
    gate.add_argument(
        "--extract-spec",
        action="store_true",
        help="no reviewed spec: extract one into OUTPUT_DIR and gate against it (this proves "
        "only the extraction round trip; the report says so in its first line)",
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
        help="folder of the report, its plots and an extracted spec (default: reports, in the "
        "current folder)",
    )
    check.set_defaults(handler=commands.cmd_verify)

    fk = subcommands.add_parser(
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
    fk.set_defaults(handler=commands.cmd_fk)

    ik = subcommands.add_parser(
        "ik",
        help="joint vector that puts the end effector at a position or pose",
        description="Solve inverse kinematics for an end-effector position, or a pose with "
        "--quat or --rpy; every result is judged by MuJoCo FK. Exit status 3 when the solver "
        "did not converge (with --all: when no solution did).",
        epilog="Give X Y Z before --seed, which takes every number after it, and options "
        f"before a lone --. {NEGATIVE_NUMBERS}",
    )
    _arm_arguments(ik)
    # Three positionals, not nargs=3 with a tuple metavar, which Python 3.11's --help rejects.
    for axis in "xyz":
        ik.add_argument(axis, type=float, metavar=axis.upper(), help=f"target {axis} [m]")
    orientation = ik.add_mutually_exclusive_group()
    orientation.add_argument(
        "--quat",
        nargs=4,
        type=float,
        metavar=("W", "X", "Y", "Z"),
        help="target orientation as a quaternion (w x y z, MuJoCo's order; normalised)",
    )
    orientation.add_argument(
        "--rpy",
        nargs=3,
        type=float,
        metavar=("R", "P", "Y"),
        help="target orientation as roll, pitch, yaw [rad] about the fixed world axes x, y, z "
        "in that order, the rotation Rz(yaw) Ry(pitch) Rx(roll) (the URDF / ROS convention)",
    )
    ik.add_argument(
        "--solver",
        help=f"one of {', '.join(s.value for s in SolverName)} (default: analytic for a pose "
        "target on an arm with a known decomposition, else ours), or with the extra [peers] "
        f"{', '.join(s.value for s in PeerName)}",
    )
    ik.add_argument(
        "--all",
        action="store_true",
        help="print every solution of every branch of the pose (analytic solver)",
    )
    ik.add_argument(
        "--lock",
        action="append",
        type=_lock,
        metavar="NAME=VALUE",
        help="hold joint NAME at VALUE [rad] (analytic solver: one joint of a 7-joint arm)",
    )
    ik.add_argument("--seed", nargs="+", type=float, metavar="Q", help="starting joint values")
    ik.add_argument("--tolerance", type=float, help="position tolerance [m] (solver default)")
    ik.add_argument(
        "--orientation-tolerance",
        type=float,
        help="orientation tolerance [rad] for pose targets (solver default)",
    )
    ik.add_argument("--max-iterations", type=int, help="iteration limit (solver default)")
    ik.add_argument("--damping", type=float, help="DLS damping (dls solvers only)")
    ik.add_argument("--json", action="store_true", help="print JSON instead of text")
    ik.set_defaults(handler=commands.cmd_ik)

    traj = subcommands.add_parser(
        "trajectories",
        help="measure the wrist-jump cures side by side (Markdown report)",
        description="Solve straight paths with each cure for position-only IK jumps (ikpy "
        "position/pose/regularised, seeded DLS, our continuity mode) and tabulate joint jumps, "
        "TCP errors and success. The reference path and the random-segment box default to the "
        "first path and region of the arm's task table (ARM as a spec file).",
    )
    _arm_arguments(traj)
    traj.add_argument("-o", "--output", default="reports/trajectories.md", help="report file")
    traj.add_argument(
        "--path",
        type=float,
        nargs=6,
        metavar="XYZ",
        help="start and end of the reference path [m] (default: the task table's first path)",
    )
    traj.add_argument(
        "--points",
        type=_count,
        default=5,
        help="waypoints of the coarse reference path (default 5, as the chapter's)",
    )
    traj.add_argument(
        "--box",
        type=float,
        nargs=6,
        metavar="XYZ",
        help="lower and upper corners of the random-segment box [m] (default: the task "
        "table's first region)",
    )
    traj.add_argument(
        "--segments",
        type=_count,
        default=20,
        help="random segments in the box (default 20; 0 for none)",
    )
    traj.add_argument("--rng-seed", type=int, default=0, help="seed of the segment generator")
    traj.set_defaults(handler=commands.cmd_trajectories)

    _add_bench_parser(subcommands)
    readers_cmd.add_parsers(subcommands)
    return parser


def _arm_arguments(parser: argparse.ArgumentParser, *, optional: bool = False) -> None:
    parser.add_argument(
        "arm",
        metavar="ARM",
        nargs="?" if optional else None,
        help="a reviewed spec file (*.toml, naming its MJCF and end effector) or an MJCF file "
        "(with --ee)" + (" (default: the arms of ./pyproject.toml)" if optional else ""),
    )
    parser.add_argument(
        "--ee",
        help="end-effector site or body name (site:NAME / body:NAME when a name is both); "
        "needed with an MJCF file",
    )
