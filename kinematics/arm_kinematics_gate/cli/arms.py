"""Which arm a command works on: a spec file, an MJCF with ``--ee``, or the configured arms.

Every command takes its arm the same way. ``ARM`` is a reviewed spec file (``*.toml``: it
names its MJCF and end effector) or an MJCF file, which then needs ``--ee``; ``--spec`` gates
an MJCF against a spec of another name. ``verify`` and ``bench`` without ``ARM`` (and ``bench``
without ``--spec``) take the arms of ``[tool.kinematics] specs`` in ``./pyproject.toml``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.config import ArmCase, arm_names, read_pyproject, resolve
from arm_kinematics_gate.errors import ConfigError
from arm_kinematics_gate.table import PYPROJECT


def is_spec_file(path: Path) -> bool:
    """Whether a command-line path names a spec file (TOML) rather than an MJCF file."""
    return path.suffix.lower() == ".toml"


def arm_case(args: argparse.Namespace) -> ArmCase:
    """The one arm the arguments name (``ARM``, ``--ee``, ``--spec`` when the command has it).

    Raises:
        ConfigError: an MJCF without ``--ee`` or a spec, or both a spec ``ARM`` and ``--spec``.
    """
    path = Path(args.arm)
    spec = getattr(args, "spec", None)
    if is_spec_file(path):
        if spec is not None:
            raise ConfigError(path, "arguments", "ARM is a spec file already: drop --spec")
        return ArmCase(arm_names([path], Path.cwd())[0], path, None, args.ee)
    if spec is not None:
        return ArmCase(arm_names([Path(spec)], Path.cwd())[0], Path(spec), path, args.ee)
    if args.ee is None:
        raise ConfigError(
            path, "arguments", "an MJCF file needs --ee NAME (or pass its spec file as ARM)"
        )
    return ArmCase(path.stem, None, path, args.ee)


def arm_cases(args: argparse.Namespace) -> list[ArmCase]:
    """The arm the arguments name, or without ``ARM`` every arm configured in ./pyproject.toml.

    Raises:
        ConfigError: no ``ARM`` and no arm configured, or ``--ee`` / ``--spec`` without ``ARM``.
    """
    if args.arm is not None:
        return [arm_case(args)]
    if args.ee is not None or getattr(args, "spec", None) is not None:
        raise ConfigError(Path("."), "arguments", "--ee and --spec need ARM (an MJCF file)")
    return configured_arms(Path(PYPROJECT))


def configured_arms(pyproject: Path) -> list[ArmCase]:
    """Every arm of ``[tool.kinematics] specs`` in a ``pyproject.toml``.

    Raises:
        ConfigError: the file lists none (the message says how to configure one).
    """
    cases = list(read_pyproject(pyproject))
    if not cases:
        raise ConfigError(
            pyproject.resolve(),
            "tool.kinematics.specs",
            "no arm configured: name one (a spec file, or an MJCF with --ee), or run "
            "`kinematics init MJCF --ee NAME` to configure it",
        )
    return cases


def load_arm(args: argparse.Namespace) -> Arm:
    """The arm the arguments name, loaded (for ``fk``, ``ik``, ``spec``, ``trajectories``).

    Raises:
        KinematicsError: see :func:`arm_case`, :func:`~arm_kinematics_gate.config.resolve` and
            :meth:`Arm.load`.
    """
    resolved = resolve(arm_case(args))
    return Arm.load(resolved.mjcf, resolved.end_effector)
