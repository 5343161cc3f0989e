"""The ``arms`` command: the arms ``./pyproject.toml`` configures, for people and for CI matrices.

Each arm's reviewed spec names its MJCF and end effector; beside it may sit a task table, and
the spec may name a URDF twin. ``--json`` prints one object per arm, the form a CI job matrix
is built from (one job per arm: ``kinematics verify <spec>``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from arm_kinematics_gate.cli.arms import pyproject_arms
from arm_kinematics_gate.model.spec_file import read_spec_file
from arm_kinematics_gate.model.task import task_path_for
from arm_kinematics_gate.status import ExitStatus
from arm_kinematics_gate.table import PYPROJECT


def add_parsers(subcommands: Any) -> None:
    """Add ``arms`` to the ``kinematics`` parser."""
    arms = subcommands.add_parser(
        "arms",
        help="list the arms ./pyproject.toml configures (spec, MJCF, end effector, task, twin)",
        description="List every arm of [tool.kinematics] specs in ./pyproject.toml: its name "
        "(the test ids carry it), reviewed spec, MJCF, end effector, task table (if one sits "
        "beside the spec) and URDF twin (if the spec names one). Exit status: 0, or 2 when the "
        "configuration or a spec is malformed.",
    )
    arms.add_argument("--json", action="store_true", help="print a JSON list instead of text")
    arms.set_defaults(handler=cmd_arms)


def arm_fields(spec: Path, name: str) -> dict[str, Any]:
    """What ``arms --json`` says of one arm: name, spec, mjcf, end_effector, task, urdf.

    Raises:
        SpecFormatError: the spec file is missing or malformed.
    """
    spec_file = read_spec_file(spec)
    task = task_path_for(spec)
    return {
        "name": name,
        "spec": str(spec),
        "mjcf": None if spec_file.mjcf is None else str(spec_file.mjcf),
        "end_effector": f"{spec_file.spec.end_effector_kind}:{spec_file.spec.end_effector}",
        "task": str(task) if task.exists() else None,
        "urdf": None if spec_file.urdf is None else str(spec_file.urdf.urdf),
    }


def cmd_arms(args: argparse.Namespace) -> int:
    """``kinematics arms``: every configured arm, one line (or one JSON object) each."""
    configs = pyproject_arms(Path(PYPROJECT))
    # The table lists spec files only, so every configured arm has one.
    fields = [arm_fields(c.spec, c.name) for c in configs if c.spec is not None]
    if args.json:
        print(json.dumps(fields))
        return ExitStatus.OK
    for arm in fields:
        extras = [f"task {arm['task']}" if arm["task"] else "no task table"]
        extras.append(f"twin {arm['urdf']}" if arm["urdf"] else "no URDF twin")
        print(
            f"{arm['name']}: {arm['spec']} -> {arm['mjcf']} at {arm['end_effector']} "
            f"({', '.join(extras)})"
        )
    return ExitStatus.OK
