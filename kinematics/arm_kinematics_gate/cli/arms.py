"""Which arm a command works on: a spec file, an MJCF with ``--ee``, or the configured arms.

Every command takes its arm the same way. ``ARM`` is a reviewed spec file (``*.toml``: it
names its MJCF and end effector) or an MJCF file, which then needs ``--ee``; ``--spec`` gates
an MJCF against a spec of another name. ``verify`` and ``bench`` without ``ARM`` (and ``bench``
without ``--spec``) take the arms of ``[tool.kinematics] specs`` in ``./pyproject.toml``,
which the ``arms`` command lists (``--json``: one object per arm, the form a CI job matrix is
built from, one job per arm: ``kinematics verify <spec>``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.config import ArmConfig, read_pyproject
from arm_kinematics_gate.errors import ArgumentError, ConfigError, KinematicsError
from arm_kinematics_gate.model.spec_file import read_spec_file
from arm_kinematics_gate.model.task import task_path_for
from arm_kinematics_gate.status import ExitStatus
from arm_kinematics_gate.table import PYPROJECT


def is_spec_file(path: Path) -> bool:
    """Whether a command-line path names a spec file (TOML) rather than an MJCF file."""
    return path.suffix.lower() == ".toml"


def arm_config(args: argparse.Namespace) -> ArmConfig:
    """The one arm the arguments name (``ARM``, ``--ee``, ``--spec`` when the command has it).

    An MJCF and end effector that ./pyproject.toml lists a reviewed spec for are that spec's
    arm (unless ``--spec`` names another, or ``--extract-spec`` asks for a fresh one).

    Raises:
        ArgumentError: an MJCF without ``--ee`` or a spec, or both a spec ``ARM`` and ``--spec``.
    """
    path = Path(args.arm)
    spec = getattr(args, "spec", None)
    if not is_spec_file(path):
        if spec is None and args.ee is not None and not getattr(args, "extract_spec", False):
            spec = listed_spec(path, args.ee)
        return ArmConfig(None if spec is None else Path(spec), path, args.ee)
    if spec is not None:
        raise ArgumentError(f"ARM {str(path)!r} is a spec file already: drop --spec")
    return ArmConfig(path, None, args.ee)


def listed_spec(mjcf: Path, end_effector: str) -> Path | None:
    """The reviewed spec ./pyproject.toml lists for this MJCF and end effector, if any.

    Raises:
        ConfigError: ./pyproject.toml is malformed.
    """
    name = end_effector.partition(":")[2] or end_effector
    for config in read_pyproject(Path(PYPROJECT)):
        assert config.spec is not None  # the table lists spec files
        try:
            listed = read_spec_file(config.spec)
        except KinematicsError:
            continue  # a broken spec names no arm; its own checks report it
        same_file = listed.mjcf is not None and listed.mjcf.resolve() == mjcf.resolve()
        if same_file and listed.spec.end_effector == name:
            return config.spec
    return None


def arm_configs(args: argparse.Namespace) -> list[ArmConfig]:
    """The arm the arguments name, or without ``ARM`` every arm configured in ./pyproject.toml.

    ``--spec SPEC`` without ``ARM`` is the spec's own arm (it names its MJCF), as ``bench``
    takes it.

    Raises:
        ArgumentError: ``--ee`` without ``ARM`` or ``--spec``.
        ConfigError: no ``ARM`` and no arm configured.
    """
    if args.arm is not None:
        return [arm_config(args)]
    spec = getattr(args, "spec", None)
    if spec is not None:
        return [ArmConfig(Path(spec), None, args.ee)]
    if args.ee is not None:
        raise ArgumentError("--ee needs ARM (an MJCF file) or --spec SPEC")
    return pyproject_arms(Path(PYPROJECT))


def pyproject_arms(pyproject: Path) -> list[ArmConfig]:
    """Every arm of ``[tool.kinematics] specs`` in a ``pyproject.toml``.

    Raises:
        ConfigError: the file lists none (the message says how to configure one).
    """
    configs = list(read_pyproject(pyproject))
    if not configs:
        raise ConfigError(
            pyproject.resolve(),
            "tool.kinematics.specs",
            "no arm configured: name one (a spec file, or an MJCF with --ee), or run "
            "`kinematics init MJCF --ee NAME` to configure it",
        )
    return configs


def load_arm(args: argparse.Namespace) -> Arm:
    """The arm the arguments name, loaded (for ``fk``, ``ik``, ``spec``, ``readers``, ...).

    Raises:
        KinematicsError: see :func:`arm_config` and :meth:`Arm.configured`.
    """
    return Arm.configured(arm_config(args))


def add_arm_arguments(parser: argparse.ArgumentParser, *, optional: bool = False) -> None:
    """``ARM`` and ``--ee``, the way every command takes its arm."""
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
