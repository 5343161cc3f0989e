"""The history commands: ``diff`` (two files, or every arm at a git revision) and ``log``.

A file argument is a path of the work tree or git's ``REV:path`` (the file at REV, its includes
and assets as they were there); a spec names its arm, so ``--ee`` is needed for two MJCF files
only. ``diff`` prints every kinematic change and its TCP effect as text, JSON or a pull-request
comment (``--format``) and exits 1 when something kinematic changed.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from arm_kinematics_gate.cli.arms import arm_config, is_spec_file, pyproject_arms
from arm_kinematics_gate.config import ArmConfig, read_pyproject
from arm_kinematics_gate.errors import ArgumentError, ParameterError
from arm_kinematics_gate.model.arm_diff import ArmDiff, Side, compare_arm
from arm_kinematics_gate.model.diff_report import (
    arm_fields,
    diff_fields,
    diff_markdown,
    diff_text,
    history_text,
)
from arm_kinematics_gate.model.effect import tcp_sample
from arm_kinematics_gate.model.extract import extract_spec, load_model
from arm_kinematics_gate.model.history import TrackedArm, diff_revision, kinematic_log
from arm_kinematics_gate.model.revisions import Repository, Snapshot
from arm_kinematics_gate.model.spec_file import read_spec_file
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.status import ExitStatus
from arm_kinematics_gate.table import PYPROJECT
from arm_kinematics_gate.verify.plots import png_bytes, tcp_effect_figure

FORMATS = ("text", "json", "markdown")


def add_parsers(subcommands: Any) -> None:
    """Add ``diff`` and ``log`` to the ``kinematics`` parser."""
    diff = subcommands.add_parser(
        "diff",
        help="every kinematic change between two revisions of an arm, and its TCP effect",
        description="Compare two revisions of an arm: two files (MJCF files or reviewed .toml "
        "specs, each a path or git's REV:path, compiled with the includes and assets of that "
        "revision), or with --rev every arm of [tool.kinematics] specs in ./pyproject.toml "
        "(or the ARMs given) at git revision REV against the work tree. Every kinematic change "
        "as the spec gate names it, and its effect on the TCP (largest displacement and turn "
        "over joint values inside both ranges, where, and which ranges shrank or grew); with "
        "--rev, whether the reviewed spec was regenerated with it. --format markdown writes a "
        "pull-request comment. Exit status: 0 nothing kinematic changed, 1 something did, 2 "
        "bad input.",
        usage="%(prog)s OLD NEW [--ee NAME] [--format FORMAT] [--plot DIR]\n"
        "       %(prog)s --rev REV [ARM ...] [--ee NAME] [--format FORMAT] [--plot DIR]",
    )
    diff.add_argument(
        "files",
        nargs="*",
        metavar="FILE",
        help="OLD and NEW: MJCF files or .toml specs, each a path or REV:path; with --rev, the "
        "arms: spec files, or MJCF files with --ee (default: the arms of ./pyproject.toml)",
    )
    diff.add_argument("--rev", help="compare the arms at this git revision with the work tree")
    diff.add_argument(
        "--ee", help="end-effector site or body name (for MJCF files; a spec names its own)"
    )
    diff.add_argument("--format", choices=FORMATS, default="text", help="default: text")
    diff.add_argument(
        "--json", action="store_const", dest="format", const="json", help="--format json"
    )
    diff.add_argument(
        "--plot",
        metavar="DIR",
        type=Path,
        help="write DIR/tcp-effect-<arm>.png (histograms of the TCP displacement and turn over "
        "the sampled configurations) for each arm whose change moves the TCP, and link it",
    )
    diff.set_defaults(handler=cmd_diff)
    log = subcommands.add_parser(
        "log",
        help="the commits that changed an arm's kinematics, and how",
        description="The kinematic history of an arm (default: every arm of ./pyproject.toml): "
        "each commit of REV_RANGE (default: HEAD, its whole history) that changed the arm's "
        "kinematics, oldest first, with its hash, date and subject, what changed and the TCP "
        "effect; each commit is compiled from its own files. Commits that touched the folders "
        "of the arm's spec and MJCF without a kinematic change are counted.",
        usage="%(prog)s [ARM] [REV_RANGE] [--ee NAME]",
    )
    log.add_argument("arm", nargs="?", metavar="ARM", help="a spec file, or an MJCF with --ee")
    log.add_argument("rev_range", nargs="?", metavar="REV_RANGE", help="e.g. main..HEAD")
    log.add_argument("--ee", help="end-effector site or body name (with an MJCF file)")
    log.set_defaults(handler=cmd_log)


def cmd_diff(args: argparse.Namespace) -> int:
    """``kinematics diff``: kinematic changes and their TCP effect; exit 1 when any."""
    if args.rev is not None:
        return _diff_revision(args)
    if len(args.files) != 2:
        args.parser.error("diff takes OLD and NEW, or --rev REV [ARM ...]")
    old, new = args.files
    with contextlib.ExitStack() as stack:
        located = [_locate(stack, path) for path in args.files]
        specs = [_spec_side(path, snapshot) for path, snapshot in located]
        end_effector = args.ee or next(
            (f"{s.end_effector_kind}:{s.end_effector}" for s in specs if s is not None), None
        )
        kinematics = [
            spec if spec is not None else _mjcf_side(path, snapshot, end_effector)
            for spec, (path, snapshot) in zip(specs, located, strict=True)
        ]
    diff = compare_arm(Path(new).name, Side(old, kinematics[0]), Side(new, kinematics[1]))
    (diff,) = _with_plots([diff], args.plot)
    _write(
        args.format, diff_fields(diff), diff_markdown([diff], f"{old} -> {new}"), diff_text(diff)
    )
    return ExitStatus.FAILED if diff.changed else ExitStatus.OK


def _write(form: str, fields: dict[str, Any], markdown: str, text: str) -> None:
    """Print the JSON ``fields``, the ``markdown`` or the ``text``, as ``--format`` says."""
    sys.stdout.write({"json": json.dumps(fields) + "\n", "markdown": markdown, "text": text}[form])


def _with_plots(diffs: Sequence[ArmDiff], directory: Path | None) -> list[ArmDiff]:
    """The diffs, each whose change moves the TCP with its plot written to ``directory``."""
    if directory is None:
        return list(diffs)
    directory.mkdir(parents=True, exist_ok=True)
    plotted = []
    for diff in diffs:
        if diff.kinematics is not None and diff.effect is not None and diff.effect.moves_tcp:
            path = directory / f"tcp-effect-{_file_stem(diff.name)}.png"
            figure = tcp_effect_figure(tcp_sample(*diff.kinematics), diff.effect, diff.name)
            path.write_bytes(png_bytes(figure))
            diff = dataclasses.replace(diff, plot=str(path))
        plotted.append(diff)
    return plotted


def _file_stem(name: str) -> str:
    """An arm's name in a file name: without .xml/.toml, each character not in [A-Za-z0-9.-] _."""
    stem = Path(name).stem if Path(name).suffix in (".xml", ".toml") else name
    return re.sub(r"[^A-Za-z0-9.-]", "_", stem)


def _locate(stack: contextlib.ExitStack, argument: str) -> tuple[Path, Snapshot | None]:
    """Where a file argument is: a path, or for ``REV:path`` the file in REV's snapshot."""
    rev, colon, path = argument.partition(":")
    if Path(argument).exists() or not (rev and colon):
        return Path(argument), None
    repo = Repository.containing()
    if path.startswith(("./", "../")):
        path = repo.relative(path)  # git's REV:./path is relative to the current folder
    snapshot = stack.enter_context(Snapshot(repo))
    snapshot.checkout(repo.commit(rev), rev)
    return snapshot.file(path), snapshot


def _spec_side(path: Path, snapshot: Snapshot | None) -> KinematicSpec | None:
    """The kinematics of a .toml spec file; None for an MJCF file."""
    if not is_spec_file(path):
        return None
    with snapshot.naming() if snapshot else contextlib.nullcontext():
        return read_spec_file(path).spec


def _mjcf_side(path: Path, snapshot: Snapshot | None, end_effector: str | None) -> KinematicSpec:
    """The kinematics of an MJCF file at ``end_effector``."""
    with snapshot.naming() if snapshot else contextlib.nullcontext():
        if end_effector is None:
            raise ParameterError(
                "--ee", None, f"{str(path)!r} is an MJCF file: name its end effector"
            )
        return extract_spec(load_model(path), end_effector, source=path)


def _diff_revision(args: argparse.Namespace) -> int:
    """``kinematics diff --rev REV [ARM...]``: every arm at REV against the work tree."""
    repo = Repository.containing()
    pyproject = None if args.files else Path(PYPROJECT)
    today = _arms(args.files, args.ee)
    found = diff_revision(repo, args.rev, today, pyproject)
    if not found.arms:
        pyproject_arms(Path(PYPROJECT))  # raises: no arm configured, with how to configure one
    found = dataclasses.replace(found, arms=tuple(_with_plots(found.arms, args.plot)))
    fields = {"rev": found.rev, "commit": found.commit, "changed": found.changed}
    _write(
        args.format,
        {**fields, "arms": [arm_fields(d) for d in found.arms]},
        diff_markdown(found.arms, f"`{found.rev}` ({found.commit[:10]}) -> the work tree"),
        "".join(diff_text(d, named=True) for d in found.arms),
    )
    return ExitStatus.FAILED if found.changed else ExitStatus.OK


def _arms(files: list[str], end_effector: str | None) -> list[ArmConfig]:
    """The arms ``ARM...`` name (``--ee`` goes with them), else every arm of ./pyproject.toml."""
    if not files:
        if end_effector is not None:
            raise ArgumentError("--ee needs ARM (an MJCF file)")
        return list(read_pyproject(Path(PYPROJECT)))
    return [arm_config(argparse.Namespace(arm=f, ee=end_effector)) for f in files]


def cmd_log(args: argparse.Namespace) -> int:
    """``kinematics log``: the commits of a range that changed each arm's kinematics."""
    arm, rev_range = args.arm, args.rev_range
    # One argument is ARM when it names a file, else REV_RANGE.
    if rev_range is None and arm is not None:
        path = Path(arm)
        if not (path.exists() or path.suffix.lower() in (".toml", ".xml")):
            arm, rev_range = None, arm
    configs = _arms([] if arm is None else [arm], args.ee) or pyproject_arms(Path(PYPROJECT))
    repo = Repository.containing()
    arms = [TrackedArm.of(repo, config) for config in configs]
    for history in kinematic_log(repo, arms, rev_range or "HEAD"):
        sys.stdout.write(history_text(history))
    return ExitStatus.OK
