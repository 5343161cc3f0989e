"""The ``readers`` and ``diff`` commands: other tools' reading of the arm, and what a change means.

``kinematics readers ARM [--urdf FILE --tip LINK]`` (ARM: a spec file, or an MJCF with
``--ee NAME``) compares every independent
reader with MuJoCo and explains each disagreement (exit 0 all agree, 1 one disagrees, 2 bad
input). ``kinematics diff OLD NEW --ee NAME`` lists every kinematic change between two MJCF
files or specs and its effect on the TCP (exit 0 nothing kinematic changed, 1 something did,
2 bad input).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.cli.arms import arm_config, is_spec_file
from arm_kinematics_gate.errors import ParameterError
from arm_kinematics_gate.model.diff import angle_unit_hint, diff_specs, format_diff
from arm_kinematics_gate.model.effect import tcp_effect
from arm_kinematics_gate.model.extract import extract_spec, load_model
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.model.spec_file import SpecFile, read_spec_file
from arm_kinematics_gate.model.twin import UrdfTwin
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.readers.run import NotRun, read_all
from arm_kinematics_gate.readers.urdf import urdf_path
from arm_kinematics_gate.status import ExitStatus

SAMPLES = 1000


def add_parsers(subcommands: Any) -> None:
    """Add the ``readers`` and ``diff`` subcommands to the ``kinematics`` parser."""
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
    readers.add_argument("--urdf", type=Path, help="the arm's URDF twin")
    readers.add_argument("--tip", help="the URDF link that is the end effector (with --urdf)")
    readers.add_argument(
        "--joint",
        action="append",
        default=[],
        metavar="MJCF=URDF",
        help="URDF name of an MJCF joint whose names differ (repeat per joint)",
    )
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

    diff = subcommands.add_parser(
        "diff",
        help="every kinematic change between two MJCF files or specs, and its TCP effect",
        description="Compare two revisions of an arm (MJCF files or reviewed .toml specs; for "
        "git, write the old one with `git show REV:path > old.xml`): every kinematic change "
        "as the spec gate names it, and its effect on the TCP (largest displacement and turn "
        "over joint values inside both ranges, where, and which ranges shrank or grew). "
        "Exit status: 0 nothing kinematic changed, 1 something did, 2 bad input.",
    )
    diff.add_argument("old", help="the arm before: MJCF file or .toml spec")
    diff.add_argument("new", help="the arm after: MJCF file or .toml spec")
    diff.add_argument("--ee", help="end-effector site or body name (needed for MJCF files)")
    diff.add_argument("--json", action="store_true", help="print JSON instead of text")
    diff.set_defaults(handler=cmd_diff)


def cmd_readers(args: argparse.Namespace) -> int:
    """``kinematics readers``: every reader against MuJoCo; exit 1 when one disagrees."""
    if (args.urdf is None) != (args.tip is None):
        raise ParameterError("--urdf / --tip", args.urdf or args.tip, "give both or neither")
    if args.samples < 1:
        raise ParameterError("--samples", args.samples, "must be >= 1")
    arm = Arm.configured(arm_config(args))
    twin = _twin(args, arm.reviewed)
    if twin is not None:
        urdf_path(twin.urdf, twin.tip)  # a missing file or tip fails before any reading
    q = uniform_configs(arm.spec, np.random.default_rng(args.rng_seed), args.samples)
    outcomes = read_all(arm, twin, q)
    # A reader that cannot read the file (a known limitation of its own) agrees no more than
    # one that misreads it: both are reported with their explanation and exit 1.
    agree = all(o.agrees for o in outcomes if not isinstance(o, NotRun))
    if args.json:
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
        print(json.dumps(fields))
    else:
        print(f"{arm.mjcf} --ee {arm.spec.end_effector}: {args.samples} configurations")
        for outcome in outcomes:
            print(outcome.text())
        print("every reader agrees with MuJoCo" if agree else "a reader DISAGREES with MuJoCo")
    return ExitStatus.OK if agree else ExitStatus.FAILED


def _twin(args: argparse.Namespace, spec_file: SpecFile | None) -> UrdfTwin | None:
    """The twin the options name, else the one the arm's spec file names, if any."""
    if args.urdf is not None:
        joints = []
        for item in args.joint:
            mjcf, sep, urdf = item.partition("=")
            if not (sep and mjcf and urdf):
                raise ParameterError("--joint", item, "write MJCF_JOINT=URDF_JOINT")
            joints.append((mjcf, urdf))
        return UrdfTwin(
            urdf=args.urdf,
            tip=args.tip,
            joints=tuple(joints),
            base=None if args.base is None else tuple(args.base),
            tool=None if args.tool is None else tuple(args.tool),
        )
    return None if spec_file is None else spec_file.urdf


def cmd_diff(args: argparse.Namespace) -> int:
    """``kinematics diff``: kinematic changes and their TCP effect; exit 1 when any."""
    old, new = (_spec(path, args.ee) for path in (args.old, args.new))
    changes = diff_specs(old, new)
    effect = tcp_effect(old, new) if changes else None
    if args.json:
        fields = {
            "old": args.old,
            "new": args.new,
            "changed": bool(changes),
            "changes": [
                {
                    "where": c.where,
                    "quantity": c.quantity,
                    "old": c.old,
                    "new": c.new,
                    "size": c.size,
                    "unit": c.unit,
                }
                for c in changes
            ],
            "tcp_effect": None if effect is None else effect.to_json(),
        }
        print(json.dumps(fields))
    elif not changes:
        print(f"no kinematic change: {args.old} -> {args.new} (looks and dynamics only, if any)")
    else:
        hint = angle_unit_hint(old, new)
        sys.stdout.write(
            f"{len(changes)} kinematic change(s) {args.old} -> {args.new}:\n"
            f"{format_diff(changes)}\n" + (f"{hint}\n" if hint else "") + f"{effect}\n"
        )
    return ExitStatus.FAILED if changes else ExitStatus.OK


def _spec(path: str, end_effector: str | None) -> KinematicSpec:
    """The kinematics of an MJCF file (at ``end_effector``) or of a .toml spec file."""
    if is_spec_file(Path(path)):
        return read_spec_file(path).spec
    if end_effector is None:
        raise ParameterError("--ee", None, f"{path!r} is an MJCF file: name its end effector")
    return extract_spec(load_model(path), end_effector, source=path)
