"""The pose commands: ``fk`` (the end-effector pose of a joint vector, MuJoCo's) and ``ik``.

``ik`` solves for a position, or a pose with ``--quat`` / ``--rpy``, with any solver (``--all``:
every analytic branch); every answer is judged by MuJoCo FK, and exit status 3 says that nothing
converged. What they print is :mod:`arm_kinematics_gate.cli.output`.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.cli.arms import add_arm_arguments, load_arm
from arm_kinematics_gate.cli.batch_ik import batch_csv, read_targets, solve_batch
from arm_kinematics_gate.cli.output import (
    emit,
    ik_all_fields,
    ik_all_text,
    ik_fields,
    ik_orientation,
    ik_text,
    pose_fields,
    pose_text,
)
from arm_kinematics_gate.errors import ArgumentError, NoDecompositionError, SolverParameterError
from arm_kinematics_gate.ik import AnalyticSolver, PeerName, SolverName, Target, make_solver
from arm_kinematics_gate.status import ExitStatus

NEGATIVE_NUMBERS = "Write values like -1e-3 after a lone -- (argparse would read them as options)."


def add_parsers(subcommands: Any) -> None:
    """Add ``fk`` and ``ik`` to the ``kinematics`` parser."""
    fk = subcommands.add_parser(
        "fk",
        help="end-effector pose of a joint vector (MuJoCo FK)",
        description="Print the end-effector pose for joint values Q (one per chain joint, "
        "base to tip, radians or metres).",
        epilog=NEGATIVE_NUMBERS,
    )
    add_arm_arguments(fk)
    fk.add_argument("q", nargs="+", type=float, metavar="Q", help="joint values [rad or m]")
    fk.add_argument("--json", action="store_true", help="print JSON instead of text")
    fk.add_argument(
        "--allow-out-of-range",
        action="store_true",
        help="accept joint values outside the joint limits",
    )
    fk.set_defaults(handler=cmd_fk)
    _add_ik(subcommands)


def _add_ik(subcommands: Any) -> None:
    ik = subcommands.add_parser(
        "ik",
        help="joint vector that puts the end effector at a position or pose",
        description="Solve inverse kinematics for an end-effector position, or a pose with "
        "--quat or --rpy; every result is judged by MuJoCo FK. Exit status 3 when the solver "
        "did not converge (with --all: when no solution did).",
        epilog="Give X Y Z before --seed, which takes every number after it, and options "
        f"before a lone --. {NEGATIVE_NUMBERS}",
    )
    add_arm_arguments(ik)
    _add_ik_target(ik)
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
    ik.set_defaults(handler=cmd_ik)


def _add_ik_target(ik: argparse.ArgumentParser) -> None:
    """``ik``'s target: X Y Z with --quat or --rpy, or --batch FILE."""
    # Three positionals, not nargs=3 with a tuple metavar, which Python 3.11's --help rejects.
    # Each takes exactly one value but is not required, since --batch FILE replaces them
    # (cmd_ik says which are missing): nargs="?" would let Python 3.11's argparse match them,
    # empty, together with ARM, and then refuse X Y Z after options and a lone --.
    for axis in "xyz":
        coordinate = ik.add_argument(
            axis, type=float, metavar=axis.upper(), help=f"target {axis} [m]"
        )
        coordinate.required = False
    ik.add_argument(
        "--batch",
        metavar="FILE",
        help="solve every target of FILE instead of X Y Z: a .npy array ((N, 3) positions, "
        "(N, 7) positions and quaternions w x y z, or (N, 4, 4) poses) or a CSV file of rows "
        "of 3 or 7 numbers; prints one CSV row per target (converged, errors, joint values); "
        "exit status 3 when any did not converge",
    )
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


def cmd_fk(args: argparse.Namespace) -> int:
    """``kinematics fk``: the end-effector pose of a joint vector (MuJoCo FK)."""
    arm = load_arm(args)
    q = arm.spec.check_q(args.q, within_limits=not args.allow_out_of_range)
    fields = pose_fields(arm.spec, q, arm.mujoco.forward(q))
    emit(args.json, fields, pose_text(fields))
    return ExitStatus.OK


def cmd_ik(args: argparse.Namespace) -> int:
    """``kinematics ik``: solve for a position or pose; exit 3 when nothing converged."""
    arm = load_arm(args)
    params: dict[str, Any] = {
        name: value
        for name in ("tolerance", "orientation_tolerance", "max_iterations", "damping")
        if (value := getattr(args, name)) is not None
    }
    if args.lock:
        params["lock"] = dict(args.lock)
    if args.batch is not None:
        return _ik_batch(arm, args, params)
    missing = [axis.upper() for axis in "xyz" if getattr(args, axis) is None]
    if missing:  # argparse's own message, as if X Y Z were required
        args.parser.error(f"the following arguments are required: {', '.join(missing)}")
    target = Target(np.array([args.x, args.y, args.z]), ik_orientation(args.quat, args.rpy))
    name = args.solver or _default_ik_solver(arm, target.rotation is not None, args)
    solver = make_solver(name, arm, **params)
    if not args.all:
        result = solver.solve(target, args.seed)
        emit(args.json, ik_fields(result, target), ik_text(result, arm.spec))
        return ExitStatus.OK if result.converged else ExitStatus.NOT_CONVERGED
    if not isinstance(solver, AnalyticSolver):
        raise SolverParameterError(
            name, "all", True, "only the analytic solver lists every branch of a pose"
        )
    solutions = solver.solve_all(target)
    emit(args.json, ik_all_fields(solutions), ik_all_text(solutions, arm.spec))
    return ExitStatus.OK if solutions.converged else ExitStatus.NOT_CONVERGED


def _ik_batch(arm: Arm, args: argparse.Namespace, params: dict[str, Any]) -> int:
    """``ik --batch FILE``: every target of the file, one CSV row each; exit 3 if any missed."""
    given = {
        "X Y Z": args.x,
        "--quat": args.quat,
        "--rpy": args.rpy,
        "--all": args.all or None,
        "--json": args.json or None,
    }
    for option, value in given.items():
        if value is not None:
            raise ArgumentError(f"--batch FILE takes its targets from the file, not {option}")
    positions, rotations = read_targets(args.batch)
    name = args.solver or _default_ik_solver(arm, rotations is not None, args)
    solver = make_solver(name, arm, **params)
    seed = None if args.seed is None else arm.spec.check_q(args.seed, within_limits=True)
    results, judged_by = solve_batch(solver, positions, rotations, seed)
    rows = list(results)
    sys.stdout.write(batch_csv(arm.spec, solver.name, judged_by, rows))
    return ExitStatus.OK if all(r.converged for r in rows) else ExitStatus.NOT_CONVERGED


def _default_ik_solver(arm: Arm, pose: bool, args: argparse.Namespace) -> SolverName:
    """The ``ik`` solver when --solver is not given.

    analytic for a pose on an arm with a known decomposition, or when --lock or --all ask for
    it (so that a refusal says why); ours otherwise.
    """
    if not pose:
        return SolverName.OURS
    if args.lock or args.all:
        return SolverName.ANALYTIC
    try:
        AnalyticSolver(arm)
    except NoDecompositionError:
        return SolverName.OURS
    return SolverName.ANALYTIC
