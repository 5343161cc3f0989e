"""Command line: ``kinematics <command>`` (also ``python -m kinematics``).

Commands: ``spec`` (extract the reviewed spec), ``verify`` (run the suite on an arm and write
its report).

Every :class:`~kinematics.errors.KinematicsError` becomes one line on stderr and exit status 2;
no traceback reaches the user for bad input. ``verify`` exits 1 when a check failed.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from kinematics.errors import KinematicsError
from kinematics.extract import extract_spec, load_model
from kinematics.spec import save_spec, spec_header, spec_to_toml
from kinematics.suite import Profile
from kinematics.verify import VerifyRequest, verify

EXIT_OK = 0
EXIT_BAD_INPUT = 2


def _workers(text: str) -> str:
    """pytest-xdist's ``-n``: auto, logical, or a number of worker processes."""
    if text in ("auto", "logical") or (text.isdigit() and text.isascii()):
        return text
    raise argparse.ArgumentTypeError(f"expected auto, logical or a count, got {text!r}")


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
    return EXIT_OK


def _cmd_verify(args: argparse.Namespace) -> int:
    request = VerifyRequest(
        mjcf=Path(args.mjcf),
        end_effector=args.ee,
        spec=None if args.spec is None else Path(args.spec),
        profile=Profile(args.profile),
        workers=args.workers,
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
    verdict = "PASSED" if run.status == EXIT_OK else "FAILED"
    print(f"{verdict} {request.mjcf.name} --ee {request.end_effector}: {run.suite.summary}")
    print(f"report: {outcome.report} (plots: {', '.join(p.name for p in outcome.plots)})")
    return run.status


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
        "--output-dir",
        default="reports",
        help="folder of the report, its plots and an extracted spec (default: reports)",
    )
    check.set_defaults(handler=_cmd_verify)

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
        print(f"kinematics: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return status
