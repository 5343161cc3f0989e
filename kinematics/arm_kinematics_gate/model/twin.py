"""The arm's URDF twin as its spec file names it: optional top-level fields of the spec.

::

    urdf = "ur5e.urdf"                  # relative to the spec file
    urdf_tip = "tool0"                  # the URDF link that is the MJCF end effector
    urdf_joints = { joint1 = "fer_joint1" }  # MJCF joint -> URDF joint, where names differ
    urdf_base = [0, 0, 0, 0, 0, 3.141592653589793]  # URDF root in the MJCF world: x y z r p y
    urdf_tool = [0, 0, 0, 0, 0, 0]      # URDF tip in the MJCF end-effector frame: x y z r p y
    urdf_tolerance = [1e-05, 5e-05]     # what the two files agree to: metres, radians

Only ``urdf`` and ``urdf_tip`` are required (together). The two transforms are declared
differences: without them the twin must match the MJCF frame for frame at the base and tool.
Without ``urdf_tolerance`` it must match to the spec gate's round-off (1e-9 m and rad); an
exporter that rounds (onshape-to-robot writes 6 significant digits) declares what it keeps.

They are the user's, not the MJCF's: regenerating a spec over an existing file keeps them
(:class:`TwinFields`), written in one canonical place and form (:meth:`TwinFields.toml_lines`):
after ``end_effector``, in the order above, ``urdf_joints`` in the chain's joint order, every
number as its shortest exact float, so the same fields always give the same text.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from typing import Any, cast

from arm_kinematics_gate.errors import SpecFormatError
from arm_kinematics_gate.model.fields import FieldReader, is_number

TWIN_KEYS = frozenset(
    {"urdf", "urdf_tip", "urdf_joints", "urdf_base", "urdf_tool", "urdf_tolerance"}
)

Origin = tuple[float, float, float, float, float, float]


@dataclass(frozen=True)
class UrdfTwin:
    """A URDF description of the same arm, to be read by other tools and compared.

    Attributes:
        urdf: the URDF file.
        tip: the URDF link that corresponds to the MJCF end effector.
        joints: MJCF joint name -> URDF joint name, for joints whose names differ.
        base: declared pose of the URDF root link in the MJCF world (x y z roll pitch yaw
            [m, rad]), or None for none.
        tool: declared pose of the URDF tip link in the MJCF end-effector frame, or None.
        tolerance: declared agreement of the two files, (metres, radians), or None for the
            readers' default.
    """

    urdf: Path
    tip: str
    joints: tuple[tuple[str, str], ...] = ()
    base: Origin | None = None
    tool: Origin | None = None
    tolerance: tuple[float, float] | None = None

    def urdf_joint(self, mjcf_joint: str) -> str:
        """The URDF name of an MJCF joint (the same name unless mapped)."""
        return dict(self.joints).get(mjcf_joint, mjcf_joint)


@dataclass(frozen=True)
class TwinFields:
    """The twin as a spec file names it: the twin and its ``urdf`` path as written.

    Attributes:
        urdf: the ``urdf`` field's text (relative to the spec file's folder, or absolute).
        twin: the twin it names.
        notes: (field, comment) pairs: a comment to write above a field (``kinematics init``
            says what it fitted); not read back, so a regenerated spec drops them.
    """

    urdf: str
    twin: UrdfTwin
    notes: tuple[tuple[str, str], ...] = ()

    def normalised(self) -> TwinFields:
        """The fields with a relative ``urdf`` normalised and ``/``-separated.

        ``./a/../b.urdf`` is ``b.urdf`` (lexically, as the spec file's folder resolves it); an
        absolute one is kept.
        """
        if PurePosixPath(self.urdf).is_absolute() or Path(self.urdf).is_absolute():
            return self
        return TwinFields(Path(os.path.normpath(self.urdf)).as_posix(), self.twin)

    def toml_lines(self, joint_order: Sequence[str]) -> list[str]:
        """The fields' canonical TOML lines (``urdf_joints`` in ``joint_order``, then sorted)."""
        twin = self.twin
        lines = [f"urdf = {toml_str(self.urdf)}", f"urdf_tip = {toml_str(twin.tip)}"]
        if twin.joints:
            mapping = dict(twin.joints)
            order = [j for j in joint_order if j in mapping]
            order += sorted(set(mapping) - set(order))
            pairs = ", ".join(f"{toml_key(k)} = {toml_str(mapping[k])}" for k in order)
            lines.append(f"urdf_joints = {{ {pairs} }}")
        notes = dict(self.notes)
        for key, values in (
            ("urdf_base", twin.base),
            ("urdf_tool", twin.tool),
            ("urdf_tolerance", twin.tolerance),
        ):
            if values is not None:
                lines += [f"# {notes[key]}"] if key in notes else []
                lines.append(f"{key} = {toml_floats(values)}")
        return lines


def toml_str(text: str) -> str:
    """A TOML basic string of ``text`` (escaped)."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"')
    escaped = "".join(c if c.isprintable() else _toml_escape(c) for c in escaped)
    return f'"{escaped}"'


def toml_floats(values: Sequence[float]) -> str:
    """A TOML array of floats: each the shortest text of the same float, never ``-0.0``."""
    return "[" + ", ".join(repr(float(v) + 0.0) for v in values) + "]"


def toml_key(key: str) -> str:
    """A TOML key: bare when it can be, else quoted."""
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else toml_str(key)


def _toml_escape(char: str) -> str:
    code = ord(char)
    return f"\\u{code:04x}" if code <= 0xFFFF else f"\\U{code:08x}"


def read_twin(doc: Mapping[str, Any], source: str, folder: Path) -> UrdfTwin | None:
    """The twin named by a spec document's top-level fields, or None when it names none.

    Args:
        doc: the parsed TOML document.
        source: the spec file, for messages.
        folder: the spec file's folder (``urdf`` is relative to it).

    Raises:
        SpecFormatError: a field is malformed, or ``urdf`` and ``urdf_tip`` come apart.
    """
    if not TWIN_KEYS & set(doc):
        return None
    r = FieldReader(source, SpecFormatError)
    for key in ("urdf", "urdf_tip"):
        value = doc.get(key)
        if not (isinstance(value, str) and value.strip()):
            problem = "the URDF twin needs urdf and urdf_tip as non-empty strings"
            raise r.fail(key, f"{problem}, got {value!r}")
    joints = doc.get("urdf_joints", {})
    if not (isinstance(joints, Mapping) and all(isinstance(v, str) and v for v in joints.values())):
        raise r.fail(
            "urdf_joints", f'expected a table of MJCF joint = "URDF joint", got {joints!r}'
        )
    origin = "six finite numbers x y z roll pitch yaw"
    tolerance = "two positive numbers [metres, radians]"
    return UrdfTwin(
        urdf=folder / doc["urdf"],
        tip=doc["urdf_tip"],
        joints=tuple((str(k), str(v)) for k, v in joints.items()),
        base=cast("Origin | None", _floats(r, doc, "urdf_base", 6, origin)),
        tool=cast("Origin | None", _floats(r, doc, "urdf_tool", 6, origin)),
        tolerance=cast(
            "tuple[float, float] | None",
            _floats(r, doc, "urdf_tolerance", 2, tolerance, positive=True),
        ),
    )


def _floats(
    r: FieldReader,
    doc: Mapping[str, Any],
    key: str,
    size: int,
    expected: str,
    positive: bool = False,
) -> tuple[float, ...] | None:
    """The field's ``size`` finite (and if asked, positive) numbers, or None when it is absent."""
    if key not in doc:
        return None
    values = doc[key]
    numbers = isinstance(values, list) and len(values) == size and all(map(is_number, values))
    if not numbers or (positive and min(values) <= 0):
        raise r.fail(key, f"expected {expected}, got {values!r}")
    return tuple(float(v) for v in values)
