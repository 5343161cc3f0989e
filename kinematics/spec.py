"""The kinematic spec of a serial arm, and its human-reviewable TOML form.

A spec is the path from the world to the end effector as MuJoCo compiles it: one
:class:`Frame` per body on the path (its translation and rotation in the parent body's frame,
and the joints it carries), then the end-effector site's own frame when the end effector is a
site. Jointless bodies stay as their own frames so a diff can name them; the FK, ikpy and
MuJoCo back ends fold them into fixed transforms. Units are those of MuJoCo's compiled model:
metres and radians, whatever the MJCF file wrote.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from kinematics.errors import JointVectorError, SpecFormatError
from kinematics.files import write_atomic

FORMAT_VERSION = 1

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


class JointType(StrEnum):
    """Joint types a serial chain can carry."""

    HINGE = "hinge"
    SLIDE = "slide"


class FrameKind(StrEnum):
    """What a frame on the path is in the MJCF."""

    BODY = "body"
    SITE = "site"


@dataclass(frozen=True)
class Joint:
    """One single-degree-of-freedom joint, in the frame of the body that carries it.

    Attributes:
        name: MJCF joint name.
        type: hinge (angle [rad]) or slide (displacement [m]).
        axis: (3,) unit axis in the body frame.
        anchor: (3,) point on the axis in the body frame [m] (MJCF ``pos``).
        range: (lower, upper) limits [rad or m], or None when the joint is unlimited.
        reference: joint value of the body's rest frame (MJCF ``ref``, MuJoCo ``qpos0``).
    """

    name: str
    type: JointType
    axis: Vec3
    anchor: Vec3 = (0.0, 0.0, 0.0)
    range: tuple[float, float] | None = None
    reference: float = 0.0


@dataclass(frozen=True)
class Frame:
    """A body or site on the path, placed in its parent body's frame.

    Attributes:
        name: MJCF body or site name.
        kind: body or site.
        translation: (3,) position in the parent frame [m].
        rotation: (4,) unit quaternion (w, x, y, z) of the frame in the parent frame.
        joints: joints the body carries, applied in order (empty for fixed frames and sites).
    """

    name: str
    kind: FrameKind
    translation: Vec3
    rotation: Quat = (1.0, 0.0, 0.0, 0.0)
    joints: tuple[Joint, ...] = ()


@dataclass(frozen=True)
class KinematicSpec:
    """A serial chain from the world to an end effector.

    Attributes:
        model: MJCF model name.
        end_effector: name of the end-effector site or body (the last frame).
        frames: frames from the world's child down to the end effector.
    """

    model: str
    end_effector: str
    frames: tuple[Frame, ...]
    joints: tuple[Joint, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.frames or self.frames[-1].name != self.end_effector:
            raise SpecFormatError(
                self.model, "end_effector", f"{self.end_effector!r} is not the last frame"
            )
        if self.frames[-1].kind is FrameKind.SITE and self.frames[-1].joints:
            raise SpecFormatError(self.model, "frames[-1]", "a site cannot carry joints")
        joints = tuple(j for f in self.frames for j in f.joints)
        names = [j.name for j in joints]
        duplicated = sorted({n for n in names if names.count(n) > 1})
        if duplicated:
            raise SpecFormatError(self.model, "joints", f"duplicated joint names {duplicated}")
        object.__setattr__(self, "joints", joints)

    @property
    def end_effector_kind(self) -> FrameKind:
        """Whether the end effector is a site or a body."""
        return self.frames[-1].kind

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Names of the chain's joints, base to tip."""
        return tuple(j.name for j in self.joints)

    @property
    def n_joints(self) -> int:
        """Number of joints (degrees of freedom) of the chain."""
        return len(self.joints)

    @property
    def lower(self) -> np.ndarray:
        """(n,) lower joint limits [rad or m]; -inf for unlimited joints."""
        return np.array([-math.inf if j.range is None else j.range[0] for j in self.joints])

    @property
    def upper(self) -> np.ndarray:
        """(n,) upper joint limits [rad or m]; +inf for unlimited joints."""
        return np.array([math.inf if j.range is None else j.range[1] for j in self.joints])

    def finite_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(n,) lower and upper bounds to sample or draw from.

        The joint ranges; for an unlimited joint one turn either way (hinge [rad]) or +-1 m
        (slide).
        """
        stand_in = np.array([math.pi if j.type is JointType.HINGE else 1.0 for j in self.joints])
        lower = np.where(np.isfinite(self.lower), self.lower, -stand_in)
        upper = np.where(np.isfinite(self.upper), self.upper, stand_in)
        return lower, upper

    def check_q(self, q: npt.ArrayLike, *, within_limits: bool = False) -> np.ndarray:
        """Validate joint vectors for this chain.

        Args:
            q: (n,) or (N, n) joint values [rad or m].
            within_limits: also require every value inside its joint range.

        Returns:
            The joint values as a float array of the same shape.

        Raises:
            JointVectorError: wrong length, non-finite entries, or (when asked) out of range.
        """
        try:
            arr = np.asarray(q, dtype=float)
        except (TypeError, ValueError) as exc:
            raise JointVectorError(f"not numeric ({exc})", self.joint_names) from None
        n = self.n_joints
        if arr.ndim not in (1, 2) or arr.shape[-1] != n:
            raise JointVectorError(
                f"shape {arr.shape}, expected ({n},) or (N, {n}) - pass only the {n} joint "
                "values, not ikpy's full-length vector",
                self.joint_names,
            )
        bad = ~np.isfinite(arr)
        if bad.any():
            cols = sorted({int(c) for c in np.nonzero(bad)[-1]})
            raise JointVectorError(
                f"non-finite value for {', '.join(self.joint_names[c] for c in cols)}",
                self.joint_names,
            )
        if within_limits:
            outside = (arr < self.lower) | (arr > self.upper)
            if outside.any():
                cols = sorted({int(c) for c in np.nonzero(outside)[-1]})
                listed = ", ".join(
                    f"{self.joint_names[c]} not in [{self.lower[c]:.6g}, {self.upper[c]:.6g}]"
                    for c in cols
                )
                raise JointVectorError(f"outside the joint limits: {listed}", self.joint_names)
        return arr


# --------------------------------------------------------------------------------------------
# TOML form


def spec_to_toml(spec: KinematicSpec, *, header: str = "") -> str:
    """Serialise a spec as TOML text that round-trips exactly through :func:`spec_from_toml`.

    Floats are written with ``repr`` (shortest exact form), so a reviewer sees ``0.176`` and
    an edit shows as a one-line diff.

    Args:
        spec: the spec to write.
        header: comment lines to put at the top (without ``#``).
    """
    lines = [f"# {line}".rstrip() for line in header.splitlines()]
    lines += [
        f"format = {FORMAT_VERSION}",
        f"model = {_toml_str(spec.model)}",
        f"end_effector = {_toml_str(spec.end_effector)}",
    ]
    for frame in spec.frames:
        lines += [
            "",
            "[[frame]]",
            f"name = {_toml_str(frame.name)}",
            f"kind = {_toml_str(frame.kind.value)}",
            f"translation = {_toml_floats(frame.translation)}",
            f"rotation = {_toml_floats(frame.rotation)}",
        ]
        for joint in frame.joints:
            lines += [
                "",
                "[[frame.joint]]",
                f"name = {_toml_str(joint.name)}",
                f"type = {_toml_str(joint.type.value)}",
                f"axis = {_toml_floats(joint.axis)}",
                f"anchor = {_toml_floats(joint.anchor)}",
            ]
            if joint.range is not None:
                lines.append(f"range = {_toml_floats(joint.range)}")
            lines.append(f"reference = {_toml_float(joint.reference)}")
    return "\n".join(lines) + "\n"


def spec_header(mjcf: str | Path, end_effector: str) -> str:
    """Comment block written at the top of a generated spec file."""
    name = Path(mjcf).name
    return (
        f"Kinematic spec of {name}, end effector {end_effector!r}.\n"
        "Generated from the compiled MuJoCo model; units are metres and radians, quaternions\n"
        "(w, x, y, z), every frame relative to its parent body. Regenerate after an intended\n"
        f"kinematic change with: kinematics spec <path>/{name} --ee {end_effector} "
        "-o <this file>\n"
        "and review the diff before committing it."
    )


def save_spec(spec: KinematicSpec, path: str | Path, *, header: str = "") -> None:
    """Write a spec as TOML (see :func:`spec_to_toml`), replacing the file atomically.

    Raises:
        OutputError: the file cannot be written.
    """
    write_atomic(path, spec_to_toml(spec, header=header))


def load_spec(path: str | Path) -> KinematicSpec:
    """Read a spec written by :func:`save_spec`.

    Raises:
        SpecFormatError: the file is missing, not UTF-8 TOML, or its fields are wrong.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecFormatError(p, "file", "no such file") from None
    except IsADirectoryError:
        raise SpecFormatError(p, "file", "is a directory, not a spec file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecFormatError(p, "file", f"cannot read ({exc})") from None
    return spec_from_toml(text, source=str(p))


def spec_from_toml(text: str, *, source: str = "<string>") -> KinematicSpec:
    """Parse the TOML form of a spec, checking every field's presence and type.

    Raises:
        SpecFormatError: naming the field at fault.
    """
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecFormatError(source, "file", f"not valid TOML ({exc})") from None
    r = _Reader(source)
    r.known(doc, _TOP_KEYS, "top level")
    version = r.get(doc, "format", int, "top level")
    if version != FORMAT_VERSION:
        raise SpecFormatError(
            source, "format", f"version {version} unknown; this program reads {FORMAT_VERSION}"
        )
    raw_frames = r.get(doc, "frame", list, "top level")
    frames = tuple(r.frame(raw, i) for i, raw in enumerate(raw_frames))
    if not frames:
        raise SpecFormatError(source, "frame", "no frames")
    try:
        return KinematicSpec(
            model=r.get(doc, "model", str, "top level"),
            end_effector=r.get(doc, "end_effector", str, "top level"),
            frames=frames,
        )
    except SpecFormatError as exc:
        raise SpecFormatError(source, exc.where, exc.problem) from None


_T = TypeVar("_T")
_TOP_KEYS = frozenset({"format", "model", "end_effector", "frame"})
_FRAME_KEYS = frozenset({"name", "kind", "translation", "rotation", "joint"})
_JOINT_KEYS = frozenset({"name", "type", "axis", "anchor", "range", "reference"})


@dataclass(frozen=True)
class _Reader:
    """Field access with messages that name the source file and field."""

    source: str

    def fail(self, where: str, problem: str) -> SpecFormatError:
        return SpecFormatError(self.source, where, problem)

    def known(self, table: Any, keys: frozenset[str], where: str) -> None:
        # A misspelt key would otherwise be dropped silently (a "rnage" makes a joint unlimited).
        unknown = sorted(set(table) - keys) if isinstance(table, Mapping) else []
        if unknown:
            valid = ", ".join(sorted(keys))
            raise self.fail(
                where, f"unknown field(s) {', '.join(map(repr, unknown))}; valid: {valid}"
            )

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
        if not (len(values) == size and all(_is_number(v) for v in values)):
            raise self.fail(f"{where}.{key}", f"expected {size} finite numbers, got {values!r}")
        return tuple(float(v) for v in values)

    def number(self, table: Any, key: str, where: str) -> float:
        if not isinstance(table, Mapping) or key not in table:
            raise self.fail(where, f"missing field {key!r}")
        if not _is_number(table[key]):
            raise self.fail(f"{where}.{key}", f"expected a finite number, got {table[key]!r}")
        return float(table[key])

    def enum(self, table: Any, key: str, kind: type[StrEnum], where: str) -> Any:
        value = self.get(table, key, str, where)
        try:
            return kind(value)
        except ValueError:
            valid = ", ".join(repr(m.value) for m in kind)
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


def _is_number(value: object) -> bool:
    # bool is an int subclass in Python; TOML's true/false must not pass as a number.
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def vec3(values: Iterable[float]) -> Vec3:
    """A 3-vector as a tuple of Python floats (from a sequence or a numpy array)."""
    x, y, z = (float(v) for v in values)
    return (x, y, z)


def quat(values: Iterable[float]) -> Quat:
    """A quaternion (w, x, y, z) as a tuple of Python floats."""
    w, x, y, z = (float(v) for v in values)
    return (w, x, y, z)


def _toml_float(value: float) -> str:
    if not math.isfinite(value):
        raise ValueError(f"cannot write non-finite {value!r} to a spec")
    return repr(float(value))


def _toml_floats(values: Sequence[float]) -> str:
    return "[" + ", ".join(_toml_float(v) for v in values) + "]"


def _toml_escape(char: str) -> str:
    code = ord(char)
    return f"\\u{code:04x}" if code <= 0xFFFF else f"\\U{code:08x}"


def _toml_str(text: str) -> str:
    escaped = text.replace("\\", "\\\\").replace('"', '\\"')
    escaped = "".join(c if c.isprintable() else _toml_escape(c) for c in escaped)
    return f'"{escaped}"'
