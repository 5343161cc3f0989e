"""The reviewed TOML form of a kinematic spec: exact round trip, and the arm it belongs to.

A spec file names the MJCF it was extracted from (``mjcf``, a path relative to the spec file) and
the end effector, so a spec file alone names an arm: ``[tool.kinematics] specs`` lists spec files
and nothing else. Values are written in the canonical form of
:mod:`arm_kinematics_gate.model.canonical`, so the same kinematics always give the same text: a
reviewer sees ``0.176``, an edit shows as a one-line diff, and an equivalent rewrite of the MJCF
shows as none. Unknown or misspelt fields are refused, never
dropped. The non-kinematic fields a user adds (the URDF twin's,
:mod:`arm_kinematics_gate.model.twin`) are written after ``end_effector`` in their own canonical
form, and a spec regenerated over an existing file keeps them (:func:`kept_twin`).
"""

from __future__ import annotations

import math
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any, TypeVar

from arm_kinematics_gate.errors import SpecFormatError, listed
from arm_kinematics_gate.files import write_atomic
from arm_kinematics_gate.model.canonical import canonical_spec
from arm_kinematics_gate.model.fields import FieldReader, is_number
from arm_kinematics_gate.model.twin import (
    TWIN_KEYS,
    TwinFields,
    UrdfTwin,
    read_twin,
    toml_floats,
    toml_str,
)
from arm_kinematics_gate.model.types import (
    Frame,
    FrameKind,
    Joint,
    JointType,
    KinematicSpec,
    quat,
    vec3,
)

FORMAT_VERSION = 1


@dataclass(frozen=True)
class SpecFile:
    """A reviewed spec file read from disk.

    Attributes:
        path: the spec file.
        spec: the kinematics it holds.
        mjcf: the MJCF file it belongs to (resolved against the spec file's folder), or None
            for a spec that does not name one.
        urdf: the arm's URDF twin (optional top-level fields,
            :mod:`arm_kinematics_gate.model.twin`), or None.
    """

    path: Path
    spec: KinematicSpec
    mjcf: Path | None
    urdf: UrdfTwin | None = None


def spec_to_toml(
    spec: KinematicSpec,
    *,
    header: str = "",
    mjcf: str | None = None,
    twin: TwinFields | None = None,
) -> str:
    """Serialise a spec as canonical TOML text that round-trips exactly.

    The values written are those of :func:`~arm_kinematics_gate.model.canonical.canonical_spec`:
    ``spec_from_toml(spec_to_toml(s)) == canonical_spec(s)``, bit for bit.

    Args:
        spec: the spec to write.
        header: comment lines to put at the top (without ``#``).
        mjcf: the MJCF file the spec belongs to, as a path relative to the spec file
            (``/``-separated), or None to name none.
        twin: the URDF twin fields to write (after ``end_effector``), or None.
    """
    spec = canonical_spec(spec)
    lines = [f"# {line}".rstrip() for line in header.splitlines()]
    lines += [f"format = {FORMAT_VERSION}", f"model = {toml_str(spec.model)}"]
    if mjcf is not None:
        lines.append(f"mjcf = {toml_str(mjcf)}")
    lines.append(f"end_effector = {toml_str(spec.end_effector)}")
    if twin is not None:
        lines += twin.toml_lines(spec.joint_names)
    for frame in spec.frames:
        lines += [
            "",
            "[[frame]]",
            f"name = {toml_str(frame.name)}",
            f"kind = {toml_str(frame.kind.value)}",
            f"translation = {toml_floats(frame.translation)}",
            f"rotation = {toml_floats(frame.rotation)}",
        ]
        for joint in frame.joints:
            lines += [
                "",
                "[[frame.joint]]",
                f"name = {toml_str(joint.name)}",
                f"type = {toml_str(joint.type.value)}",
                f"axis = {toml_floats(joint.axis)}",
                f"anchor = {toml_floats(joint.anchor)}",
            ]
            if joint.range is not None:
                lines.append(f"range = {toml_floats(joint.range)}")
            lines.append(f"reference = {float(joint.reference)!r}")
    return "\n".join(lines) + "\n"


def spec_header(mjcf: str | Path, end_effector: str) -> str:
    """Comment block written at the top of a generated spec file."""
    name = Path(mjcf).name
    return (
        f"Kinematic spec of {name}, end effector {end_effector!r}.\n"
        "Generated from the compiled MuJoCo model; units are metres and radians, quaternions\n"
        "(w, x, y, z), every frame relative to its parent body. After an intended kinematic\n"
        "change, regenerate it with `kinematics init <mjcf> --ee "
        f"{end_effector} --force`\n"
        "and review the diff before committing it."
    )


def relative_mjcf(mjcf: str | Path, spec_path: str | Path) -> str:
    """The MJCF's path relative to the spec file's folder, ``/``-separated (as a spec names it)."""
    folder = Path(spec_path).resolve().parent
    return Path(os.path.relpath(Path(mjcf).resolve(), folder)).as_posix()


def save_spec(
    spec: KinematicSpec,
    path: str | Path,
    *,
    header: str = "",
    mjcf: str | Path | None = None,
    twin: TwinFields | None = None,
) -> None:
    """Write a spec as TOML (see :func:`spec_to_toml`), replacing the file atomically.

    Args:
        spec: the spec to write.
        path: the spec file.
        header: comment lines to put at the top (without ``#``).
        mjcf: the MJCF file the spec belongs to (recorded relative to ``path``), or None.
        twin: the URDF twin fields to write (their ``urdf`` relative to ``path``), or None.

    Raises:
        OutputError: the file cannot be written.
    """
    relative = None if mjcf is None else relative_mjcf(mjcf, path)
    write_atomic(path, spec_to_toml(spec, header=header, mjcf=relative, twin=twin))


def kept_twin(existing: str | Path) -> TwinFields | None:
    """The URDF twin fields of an existing spec file, to write into the spec replacing it.

    What regenerating a spec keeps: the user added them to the reviewed file, and a new
    extraction of the MJCF knows nothing of them. A relative ``urdf`` comes back normalised
    (``./a/../b.urdf`` is ``b.urdf``), so the same fields always give the same text.

    Args:
        existing: the spec file being replaced (None comes back when there is none).

    Raises:
        SpecFormatError: the existing file is not TOML, or its twin fields are malformed
            (regenerating must not drop them in silence).
    """
    old = Path(existing)
    if not old.is_file():
        return None
    try:
        doc = tomllib.loads(old.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise SpecFormatError(
            old,
            "file",
            f"cannot read the fields to keep from it ({exc}); fix it, or delete it to start anew",
        ) from None
    twin = read_twin(doc, str(old), old.parent)
    return None if twin is None else TwinFields(str(doc["urdf"]), twin).normalised()


def read_spec_file(path: str | Path) -> SpecFile:
    """Read a spec file written by :func:`save_spec`, with the MJCF it names.

    Raises:
        SpecFormatError: the file is missing, not UTF-8 TOML, or its fields are wrong.
    """
    p = Path(path)
    r = _Reader(str(p), SpecFormatError)
    if p.is_dir():
        raise r.fail("file", "is a directory, not a spec file")
    spec, mjcf, doc = _parse(r, r.read(p))
    twin = read_twin(doc, str(p), p.parent)
    return SpecFile(path=p, spec=spec, mjcf=None if mjcf is None else p.parent / mjcf, urdf=twin)


def load_spec(path: str | Path) -> KinematicSpec:
    """The kinematics of a spec file written by :func:`save_spec`.

    Raises:
        SpecFormatError: the file is missing, not UTF-8 TOML, or its fields are wrong.
    """
    return read_spec_file(path).spec


def spec_from_toml(text: str, *, source: str = "<string>") -> KinematicSpec:
    """Parse the TOML form of a spec, checking every field's presence and type.

    Raises:
        SpecFormatError: naming the field at fault.
    """
    return _parse(_Reader(source, SpecFormatError), text)[0]


def _parse(r: _Reader, text: str) -> tuple[KinematicSpec, str | None, dict[str, Any]]:
    """The spec in ``text``, the MJCF path it names (relative to the file) if any, the document."""
    doc = r.toml(text)
    r.known(doc, _TOP_KEYS, "top level")
    version = r.get(doc, "format", int, "top level")
    if version != FORMAT_VERSION:
        raise r.fail("format", f"version {version} unknown; this program reads {FORMAT_VERSION}")
    mjcf = r.get(doc, "mjcf", str, "top level") if "mjcf" in doc else None
    if mjcf is not None and not mjcf.strip():
        raise r.fail("mjcf", "empty path")
    raw_frames = r.get(doc, "frame", list, "top level")
    frames = tuple(r.frame(raw, i) for i, raw in enumerate(raw_frames))
    if not frames:
        raise r.fail("frame", "no frames")
    try:
        spec = KinematicSpec(
            model=r.get(doc, "model", str, "top level"),
            end_effector=r.get(doc, "end_effector", str, "top level"),
            frames=frames,
        )
    except SpecFormatError as exc:
        raise r.fail(exc.where, exc.problem) from None
    return spec, mjcf, doc


_T = TypeVar("_T")
_TOP_KEYS = frozenset({"format", "model", "mjcf", "end_effector", "frame"}) | TWIN_KEYS
_FRAME_KEYS = frozenset({"name", "kind", "translation", "rotation", "joint"})
_JOINT_KEYS = frozenset({"name", "type", "axis", "anchor", "range", "reference"})


class _Reader(FieldReader):
    """The spec file's fields."""

    def get(self, table: Any, key: str, kind: type[_T], where: str) -> _T:
        if not isinstance(table, Mapping):
            raise self.fail(where, f"expected a table, got {type(table).__name__}")
        if key not in table:
            raise self.fail(where, f"missing field {key!r}")
        value = table[key]
        # bool is an int subclass in Python; TOML's true/false must not pass as a number.
        if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
            raise self.fail(
                f"{where}.{key}", f"expected {kind.__name__}, got {type(value).__name__}"
            )
        return value

    def floats(self, table: Any, key: str, size: int, where: str) -> tuple[float, ...]:
        values = self.get(table, key, list, where)
        if not (len(values) == size and all(is_number(v) for v in values)):
            raise self.fail(f"{where}.{key}", f"expected {size} finite numbers, got {values!r}")
        return tuple(float(v) for v in values)

    def number(self, table: Any, key: str, where: str) -> float:
        if not isinstance(table, Mapping) or key not in table:
            raise self.fail(where, f"missing field {key!r}")
        if not is_number(table[key]):
            raise self.fail(f"{where}.{key}", f"expected a finite number, got {table[key]!r}")
        return float(table[key])

    def enum(self, table: Any, key: str, kind: type[StrEnum], where: str) -> Any:
        value = self.get(table, key, str, where)
        try:
            return kind(value)
        except ValueError:
            valid = listed(m.value for m in kind)
            raise self.fail(f"{where}.{key}", f"{value!r} is not one of {valid}") from None

    def unit(self, values: tuple[float, ...], where: str) -> tuple[float, ...]:
        norm = math.sqrt(sum(v * v for v in values))
        if abs(norm - 1.0) > 1e-9:
            raise self.fail(where, f"expected a unit vector, norm is {norm!r}")
        return values

    def frame(self, raw: Any, index: int) -> Frame:
        where = f"frame[{index}]"
        name = self.get(raw, "name", str, where)
        where = f"frame[{index}] {name!r}"
        self.known(raw, _FRAME_KEYS, where)
        raw_joints = raw.get("joint", []) if isinstance(raw, Mapping) else []
        if not isinstance(raw_joints, list):
            raise self.fail(f"{where}.joint", "expected an array of tables")
        return Frame(
            name=name,
            kind=self.enum(raw, "kind", FrameKind, where),
            translation=vec3(self.floats(raw, "translation", 3, where)),
            rotation=quat(self.unit(self.floats(raw, "rotation", 4, where), f"{where}.rotation")),
            joints=tuple(self.joint(j, f"{where}.joint[{k}]") for k, j in enumerate(raw_joints)),
        )

    def joint(self, raw: Any, where: str) -> Joint:
        name = self.get(raw, "name", str, where)
        where = f"{where} {name!r}"
        self.known(raw, _JOINT_KEYS, where)
        limits = None
        if isinstance(raw, Mapping) and "range" in raw:
            lo, hi = self.floats(raw, "range", 2, where)
            if not lo <= hi:
                raise self.fail(f"{where}.range", f"lower {lo!r} above upper {hi!r}")
            limits = (lo, hi)
        return Joint(
            name=name,
            type=self.enum(raw, "type", JointType, where),
            axis=vec3(self.unit(self.floats(raw, "axis", 3, where), f"{where}.axis")),
            anchor=vec3(self.floats(raw, "anchor", 3, where)),
            range=limits,
            reference=self.number(raw, "reference", where),
        )
