"""The ``readers`` command: other tools' reading of the arm against MuJoCo's, explained.

``kinematics readers ARM [--urdf FILE --tip LINK]`` (ARM: a spec file, or an MJCF with
``--ee NAME``) compares every independent reader with MuJoCo and explains each disagreement
(exit 0 all agree, 1 one disagrees, 2 bad input). The twin's options are ``init``'s too
(:func:`add_twin_arguments`, :func:`twin_from`).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from arm_kinematics_gate.cli.arms import load_arm
from arm_kinematics_gate.cli.output import emit
from arm_kinematics_gate.errors import ParameterError
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.model.twin import UrdfTwin
from arm_kinematics_gate.readers.run import NotRun, read_all
from arm_kinematics_gate.readers.urdf import urdf_path
from arm_kinematics_gate.status import ExitStatus

SAMPLES = 1000


def add_parsers(subcommands: Any) -> None:
    """Add ``readers`` to the ``kinematics`` parser."""
    readers = subcommands.add_parser(
        "readers",
        help="compare other tools' reading of the arm (ikpy, pinocchio, the URDF twin) with "
        "MuJoCo's",
        description="Read the arm with every independent reader (ikpy's MJCF reader, "
        "pinocchio's MJCF reader when installed, and the URDF twin through ikpy and "
        "pinocchio), evaluate each at the same joint values as MuJoCo, and explain every "
        "disagreement: the first joint or body that differs, what and by how much, and the "
        "constant base or tool transform that fits. Exit status: 0 every reader agrees, 1 one "
        "disagrees, 2 bad input.",
    )
    readers.add_argument(
        "arm",
        metavar="ARM",
        help="a reviewed spec file (*.toml: its MJCF, end effector and URDF twin) or an MJCF "
        "file (then --ee)",
    )
    readers.add_argument(
        "--ee", help="end-effector site or body name (site:NAME / body:NAME); for an MJCF ARM"
    )
    add_twin_arguments(readers)
    for name, what in (
        ("base", "URDF root in the MJCF world"),
        ("tool", "URDF tip in the MJCF end-effector frame"),
    ):
        readers.add_argument(
            f"--{name}",
            type=float,
            nargs=6,
            metavar="V",
            help=f"declared pose of the {what}: x y z roll pitch yaw [m, rad]",
        )
    readers.add_argument(
        "--spec", help="the arm's spec file, for an MJCF ARM: its URDF twin (urdf, urdf_tip...)"
    )
    readers.add_argument(
        "--samples", type=int, default=SAMPLES, help="joint configurations (default %(default)s)"
    )
    readers.add_argument("--rng-seed", type=int, default=0, help="seed of the sample")
    readers.add_argument("--json", action="store_true", help="print JSON instead of text")
    readers.set_defaults(handler=cmd_readers)


def add_twin_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the URDF twin's options: ``--urdf``, ``--tip``, ``--joint``, ``--tolerance``."""
    parser.add_argument("--urdf", type=Path, help="the arm's URDF twin")
    parser.add_argument("--tip", help="the URDF link that is the end effector (with --urdf)")
    parser.add_argument(
        "--joint",
        action="append",
        default=[],
        metavar="MJCF=URDF",
        help="URDF name of an MJCF joint whose names differ (repeat per joint)",
    )
    parser.add_argument(
        "--tolerance",
        type=float,
        nargs=2,
        metavar=("M", "RAD"),
        help="what the twin agrees with the MJCF to, metres and radians (the spec's "
        "urdf_tolerance; default: round-off, 1e-9)",
    )


def cmd_readers(args: argparse.Namespace) -> int:
    """``kinematics readers``: every reader against MuJoCo; exit 1 when one disagrees."""
    twin = twin_from(args)
    if args.samples < 1:
        raise ParameterError("--samples", args.samples, "must be >= 1")
    arm = load_arm(args)
    twin = twin or (None if arm.reviewed is None else arm.reviewed.urdf)
    if twin is not None:
        urdf_path(twin.urdf, twin.tip)  # a missing file or tip fails before any reading
    q = uniform_configs(arm.spec, np.random.default_rng(args.rng_seed), args.samples)
    outcomes = read_all(arm, twin, q)
    # A reader that cannot read the file (a known limitation of its own) agrees no more than
    # one that misreads it: both are reported with their explanation and exit 1.
    agree = all(o.agrees for o in outcomes if not isinstance(o, NotRun))
    fields = {
        "mjcf": str(arm.mjcf),
        "end_effector": arm.spec.end_effector,
        "samples": args.samples,
        "agree": agree,
        "readers": [
            {"ran": False, "reader": str(o.reader), "reason": o.reason}
            if isinstance(o, NotRun)
            else {"ran": True, **o.to_json()}
            for o in outcomes
        ],
    }
    lines = [
        f"{arm.mjcf} --ee {arm.spec.end_effector}: {args.samples} configurations",
        *(o.text() for o in outcomes),
        "every reader agrees with MuJoCo" if agree else "a reader DISAGREES with MuJoCo",
    ]
    emit(args.json, fields, "\n".join(lines) + "\n")
    return ExitStatus.OK if agree else ExitStatus.FAILED


def twin_from(args: argparse.Namespace) -> UrdfTwin | None:
    """The twin the options of :func:`add_twin_arguments` (and ``--base``/``--tool``) name.

    Raises:
        ParameterError: ``--urdf`` without ``--tip`` or the reverse, a malformed ``--joint``,
            a tolerance not above 0.
    """
    if (args.urdf is None) != (args.tip is None):
        raise ParameterError("--urdf / --tip", args.urdf or args.tip, "give both or neither")
    if args.urdf is None:
        if args.tolerance is not None:
            raise ParameterError("--tolerance", args.tolerance, "goes with --urdf FILE --tip LINK")
        return None
    joints = []
    for item in args.joint:
        mjcf, sep, urdf = item.partition("=")
        if not (sep and mjcf and urdf):
            raise ParameterError("--joint", item, "write MJCF_JOINT=URDF_JOINT")
        joints.append((mjcf, urdf))
    if args.tolerance is not None and not min(args.tolerance) > 0:
        raise ParameterError("--tolerance", args.tolerance, "both must be > 0")
    base, tool = getattr(args, "base", None), getattr(args, "tool", None)
    return UrdfTwin(
        urdf=args.urdf,
        tip=args.tip,
        joints=tuple(joints),
        base=None if base is None else tuple(base),
        tool=None if tool is None else tuple(tool),
        tolerance=None if args.tolerance is None else tuple(args.tolerance),
    )
