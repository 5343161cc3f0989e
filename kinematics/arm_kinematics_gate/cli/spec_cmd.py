"""The spec commands: ``init`` and ``spec`` (and ``spec --check``).

``init MJCF --ee NAME`` writes the reviewed spec beside the MJCF (a second arm of the same file
gets a spec of its own) and lists it in ``./pyproject.toml``; ``spec ARM`` prints (or ``-o``
writes) the spec extracted from an MJCF; ``spec --check`` exits 1 when an MJCF lost its reviewed
kinematics. ``diff`` and ``log`` compare revisions of an arm (``diff_cmd``).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Any

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.cli.arms import add_arm_arguments, arm_configs, load_arm
from arm_kinematics_gate.cli.readers_cmd import add_twin_arguments, twin_from
from arm_kinematics_gate.config import SPEC_SUFFIX, add_spec_to_pyproject
from arm_kinematics_gate.errors import (
    ArgumentError,
    ExistingSpecError,
    KinematicsError,
)
from arm_kinematics_gate.model.gate import mismatch_report
from arm_kinematics_gate.model.spec_file import (
    kept_twin,
    read_spec_file,
    save_spec,
    spec_header,
    spec_to_toml,
)
from arm_kinematics_gate.model.twin import TwinFields
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.readers.twin_fit import twin_fields
from arm_kinematics_gate.status import ExitStatus
from arm_kinematics_gate.table import PYPROJECT


def add_parsers(subcommands: Any) -> None:
    """Add ``spec`` and ``init`` to the ``kinematics`` parser."""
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
    add_arm_arguments(spec, optional=True)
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
    spec.set_defaults(handler=cmd_spec)
    init = subcommands.add_parser(
        "init",
        help="gate an arm in this repository: write its spec and configure pytest",
        description="Extract the kinematic spec of MJCF to <MJCF folder>/<MJCF stem>"
        ".kinematics.toml (it names the MJCF and the end effector) and list it in "
        "[tool.kinematics] specs of ./pyproject.toml (created if missing; nothing else in it "
        "changes). Then `pytest` runs the arm checks on it. Review and commit both files. "
        "With --urdf FILE --tip LINK it names the arm's URDF twin, with the constant base and "
        "tool transforms the twin's frames differ by fitted (snapped to a clean value within "
        "--tolerance, commented for review).",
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
    add_twin_arguments(init)
    init.set_defaults(handler=cmd_init)


def cmd_spec(args: argparse.Namespace) -> int:
    """``kinematics spec``: print or write the extracted spec of an arm, or check it."""
    if args.check and args.output is not None:
        args.parser.error("--check writes nothing; -o goes without it")
    if args.check:
        return _check_specs(args)
    if args.arm is None:
        args.parser.error("extracting a spec needs ARM (or give --check)")
    if args.spec is not None:
        args.parser.error("--spec goes with --check")
    arm = load_arm(args)
    header = spec_header(arm.mjcf, arm.spec.end_effector)
    if args.output is None:
        sys.stdout.write(spec_to_toml(arm.spec, header=header))
    else:
        twin = kept_twin(args.output)
        save_spec(arm.spec, args.output, header=header, mjcf=arm.mjcf, twin=twin)
        print(f"wrote {args.output}: {_chain(arm.spec)}{_kept(twin)}")
    return ExitStatus.OK


def cmd_init(args: argparse.Namespace) -> int:
    """``kinematics init``: write the arm's spec beside its MJCF and list it in pyproject.toml."""
    given = twin_from(args)
    mjcf = Path(args.mjcf)
    arm = Arm.load(mjcf, args.ee)
    spec = arm.spec
    path = init_spec_path(mjcf, spec.end_effector)
    if path.exists() and not args.force:
        raise ExistingSpecError(path)
    twin, said = kept_twin(path), ""
    if given is not None:  # the twin named here, its transforms fitted (what it says after)
        twin, fitted = twin_fields(arm, given, path)
        said = "".join(f"\n{line}" for line in fitted)
    save_spec(spec, path, header=spec_header(mjcf, args.ee), mjcf=mjcf, twin=twin)
    print(f"wrote {path}: {_chain(spec)}{said or _kept(twin)}")
    pyproject = Path(PYPROJECT)
    if add_spec_to_pyproject(pyproject, path):
        print(f"listed it in [tool.kinematics] specs of {pyproject}")
    else:
        print(f"{pyproject} lists it already")
    print("review and commit both; `pytest` now runs the arm checks on it")
    return ExitStatus.OK


def init_spec_path(mjcf: Path, end_effector: str) -> Path:
    """Where ``init`` writes the spec of the arm of ``mjcf`` that ends at ``end_effector``.

    ``<MJCF stem>.kinematics.toml`` beside the MJCF; when that file is the spec of another arm
    of the same MJCF (a bimanual scene), ``<MJCF stem>.<end effector>.kinematics.toml``.
    """
    first = mjcf.with_name(mjcf.stem + SPEC_SUFFIX)
    try:
        other_arm = first.exists() and read_spec_file(first).spec.end_effector != end_effector
    except KinematicsError:
        other_arm = False  # a broken spec there is replaced only with --force, as any other
    if not other_arm:
        return first
    arm = re.sub(r"[^A-Za-z0-9_-]+", "-", end_effector).strip("-")
    return mjcf.with_name(f"{mjcf.stem}.{arm}{SPEC_SUFFIX}")


def _check_specs(args: argparse.Namespace) -> int:
    """``kinematics spec --check``: exit 1 when an MJCF lost its reviewed spec's kinematics."""
    status = ExitStatus.OK
    for config in arm_configs(args):
        if config.spec is None:
            raise ArgumentError(
                "--check needs the reviewed spec: give its spec file as ARM, or --spec SPEC"
            )
        arm = Arm.configured(config)
        reviewed = arm.reviewed
        assert reviewed is not None  # the config names a spec
        report = mismatch_report(reviewed.spec, arm.spec, spec_path=reviewed.path, mjcf=arm.mjcf)
        if report is None:
            print(f"ok {reviewed.path}: {arm.mjcf} has its kinematics ({_chain(arm.spec)})")
        else:
            print(report)
            status = ExitStatus.FAILED
    return status


def _kept(twin: TwinFields | None) -> str:
    """What a regenerated spec kept of the file it replaced."""
    return "" if twin is None else f"; kept its URDF twin (urdf = {twin.urdf!r})"


def _chain(spec: KinematicSpec) -> str:
    """The chain in a line: its joints and end effector."""
    return (
        f"{spec.n_joints} joints {', '.join(spec.joint_names)} -> {spec.end_effector_kind} "
        f"{spec.end_effector!r}"
    )
