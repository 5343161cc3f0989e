"""The ``verify`` command: run the shipped checks on each arm named and write its report."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import Any

from arm_kinematics_gate.checks.profiles import Profile
from arm_kinematics_gate.cli.arms import add_arm_arguments, arm_configs
from arm_kinematics_gate.errors import ArgumentError
from arm_kinematics_gate.files import ensure_dir, write_atomic
from arm_kinematics_gate.status import ExitStatus
from arm_kinematics_gate.verify.run import VerifyRequest, verify
from arm_kinematics_gate.verify.suite import SuiteOptions
from arm_kinematics_gate.verify.summary import read_summaries, render_merged


def add_parsers(subcommands: Any) -> None:
    """Add ``verify`` to the ``kinematics`` parser."""
    check = subcommands.add_parser(
        "verify",
        help="run the shipped checks on an arm and write its report",
        description="Run the arm checks (the spec gate, the three-way FK agreement, IK, "
        "trajectories, the task table) on an arm in a child pytest and write "
        "OUTPUT_DIR/verify-<MJCF stem>.md with every check, its figures and plots. Without "
        "ARM: every arm of [tool.kinematics] specs in ./pyproject.toml. Exit status: 0 all "
        "checks passed, 1 a check failed, 2 bad input.",
    )
    add_arm_arguments(check, optional=True)
    check.add_argument(
        "--merge",
        nargs="+",
        type=Path,
        metavar="DIR",
        help="run nothing: merge the verify-*.json summaries under these folders (one per arm, "
        "from separate runs) into OUTPUT_DIR/verify-summary.md",
    )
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
    add_quiet_option(check, "check")
    check.add_argument(
        "--output-dir",
        default="reports",
        help="folder of the report, its plots and an extracted spec (default: reports, in the "
        "current folder)",
    )
    check.set_defaults(handler=cmd_verify)


def add_quiet_option(parser: argparse.ArgumentParser, unit: str) -> None:
    """``-q``/``--quiet`` of a command that runs a child pytest, showing progress per ``unit``."""
    parser.add_argument(
        "-q",
        "--quiet",
        action="store_true",
        help=f"no progress while the {unit}s run (by default on standard error: a live bar on "
        f"a terminal, else a line per {unit} module and at least one every 10 s)",
    )


def _workers(text: str) -> str:
    """pytest-xdist's ``-n``: auto, logical, or a number of worker processes."""
    if text in ("auto", "logical") or (text.isdigit() and text.isascii()):
        return text
    raise argparse.ArgumentTypeError(f"expected auto, logical or a count, got {text!r}")


def cmd_verify(args: argparse.Namespace) -> int:
    """``kinematics verify``: run the checks on each arm named and write its report."""
    if args.merge is not None:
        return _merge(args)
    options = SuiteOptions(Profile(args.profile), args.workers, args.select)
    status = ExitStatus.OK
    for config in arm_configs(args):
        request = VerifyRequest(
            arm=config,
            extract_spec=args.extract_spec,
            options=options,
            output_dir=Path(args.output_dir),
            command=shlex.join(["kinematics", *sys.argv[1:]]),
            progress=None if args.quiet else sys.stderr,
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


def _merge(args: argparse.Namespace) -> int:
    """``verify --merge DIR...``: one summary of many arms' runs; exit 1 when one failed."""
    if args.arm is not None:
        raise ArgumentError("--merge runs no check: give folders of reports, not ARM")
    summaries = read_summaries(list(args.merge))
    out = ensure_dir(Path(args.output_dir))
    path = out / "verify-summary.md"
    write_atomic(path, render_merged(summaries, out))
    failed = [doc["arm"] for _, doc in summaries if doc["status"] != 0]
    print(
        f"merged {len(summaries)} arm(s) into {path}"
        + (f"; FAILED: {', '.join(failed)}" if failed else "")
    )
    return ExitStatus.FAILED if failed else ExitStatus.OK
