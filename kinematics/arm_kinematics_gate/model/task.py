"""An arm's task table: the user's own named targets, straight paths and regions, with tolerances.

The table sits beside the reviewed spec, ``<arm>.task.toml`` next to ``<arm>.kinematics.toml``,
and is written by hand (the spec is generated; regenerating it never touches the task). Every
arm gets the task checks for its own table; an arm without one still gets the jump-limit
property in a region chosen from its own conditioning. The file form, with an example, is in
``docs/task-table.md``: ``format = 1``, an optional ``[tolerance]`` table (``position`` [m],
``orientation`` [rad]), then ``[[target]]``, ``[[grid]]``, ``[[path]]`` and ``[[region]]``
tables, each holding the fields of its dataclass here (optional ones have the defaults below).
Unknown or misspelt fields are refused, never dropped.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from arm_kinematics_gate.config import spec_stem
from arm_kinematics_gate.errors import TaskFormatError, listed
from arm_kinematics_gate.model.fields import FieldReader
from arm_kinematics_gate.readers.text import is_rotation

FORMAT_VERSION = 1
TASK_SUFFIX = ".task.toml"
DEFAULT_POSITION_TOLERANCE = 1e-6  # [m]
DEFAULT_ORIENTATION_TOLERANCE = 1e-6  # [rad]
DEFAULT_SPACING = 0.005  # [m]
DEFAULT_MAX_STEP_DEG = 2.0  # [deg]
# No arm reaches a kilometre (the same bound as an IK target's).
MAX_COORDINATE = 1e3


@dataclass(frozen=True)
class TaskTarget:
    """A named end-effector target.

    Attributes:
        name: the target's name (in test ids).
        position: (3,) position in the world frame [m].
        rotation: (3, 3) orientation in the world frame, or None for a position target.
    """

    name: str
    position: tuple[float, float, float]
    rotation: tuple[tuple[float, float, float], ...] | None = None


@dataclass(frozen=True)
class TaskGrid:
    """A named set of position targets: every combination of the axis values.

    Attributes:
        name: the grid's name.
        x: x values [m].
        y: y values [m].
        z: z values [m].
        tolerance: position tolerance of its points [m].
    """

    name: str
    x: tuple[float, ...]
    y: tuple[float, ...]
    z: tuple[float, ...]
    tolerance: float

    def points(self) -> np.ndarray:
        """(len(x) * len(y) * len(z), 3) the grid's points [m], x slowest, z fastest."""
        return np.array([[x, y, z] for x in self.x for y in self.y for z in self.z])


@dataclass(frozen=True)
class TaskPath:
    """A straight path the wrist must follow without jumping.

    Attributes:
        name: the path's name.
        start: (3,) first point [m].
        end: (3,) last point [m].
        spacing: largest distance between waypoints [m].
        max_step_deg: largest joint-motion norm of one step [deg].
    """

    name: str
    start: tuple[float, float, float]
    end: tuple[float, float, float]
    spacing: float = DEFAULT_SPACING
    max_step_deg: float = DEFAULT_MAX_STEP_DEG


@dataclass(frozen=True)
class TaskRegion:
    """A box in which random straight segments must be followed without jumping.

    Attributes:
        name: the region's name.
        lower: (3,) lower corner [m].
        upper: (3,) upper corner [m].
        spacing: largest distance between waypoints [m].
        max_step_deg: largest joint-motion norm of one step [deg].
    """

    name: str
    lower: tuple[float, float, float]
    upper: tuple[float, float, float]
    spacing: float = DEFAULT_SPACING
    max_step_deg: float = DEFAULT_MAX_STEP_DEG


@dataclass(frozen=True)
class TaskTable:
    """An arm's task table (``docs/task-table.md`` has the file form).

    Attributes:
        source: the file it was read from.
        position_tolerance: position tolerance of the targets [m].
        orientation_tolerance: orientation tolerance of pose targets [rad].
        targets: named targets.
        grids: named grids of position targets.
        paths: straight paths for the jump check.
        regions: boxes for random straight segments.
    """

    source: str
    position_tolerance: float = DEFAULT_POSITION_TOLERANCE
    orientation_tolerance: float = DEFAULT_ORIENTATION_TOLERANCE
    targets: tuple[TaskTarget, ...] = ()
    grids: tuple[TaskGrid, ...] = ()
    paths: tuple[TaskPath, ...] = ()
    regions: tuple[TaskRegion, ...] = ()

    def target(self, name: str) -> TaskTarget:
        """The target of that name.

        Raises:
            TaskFormatError: there is none (the message lists the targets).
        """
        for target in self.targets:
            if target.name == name:
                return target
        valid = listed(t.name for t in self.targets)
        raise TaskFormatError(self.source, "target", f"no target {name!r}; targets: {valid}")


def task_path_for(spec_path: str | Path) -> Path:
    """Where an arm's task table lives: ``<arm>.task.toml`` beside ``<arm>.kinematics.toml``."""
    path = Path(spec_path)
    return path.with_name(spec_stem(path) + TASK_SUFFIX)


def find_task(spec_path: str | Path) -> TaskTable | None:
    """The task table beside a spec file, or None when there is none.

    Raises:
        TaskFormatError: the file exists but is unreadable or malformed.
    """
    path = task_path_for(spec_path)
    return load_task(path) if path.exists() else None


def load_task(path: str | Path) -> TaskTable:
    """Read a task table.

    Raises:
        TaskFormatError: the file is missing, not UTF-8 TOML, or a field is wrong (named).
    """
    p = Path(path)
    return task_from_toml(_Reader(str(p), TaskFormatError).read(p), source=str(p))


def task_from_toml(text: str, *, source: str = "<string>") -> TaskTable:
    """Parse the TOML form of a task table, checking every field.

    Raises:
        TaskFormatError: naming the field at fault.
    """
    r = _Reader(source, TaskFormatError)
    doc = r.toml(text)
    r.known(doc, {"format", "tolerance", "target", "grid", "path", "region"}, "top level")
    version = doc.get("format")
    if version != FORMAT_VERSION or isinstance(version, bool):
        raise r.fail("format", f"expected format = {FORMAT_VERSION}, got {version!r}")
    tol = doc.get("tolerance", {})
    r.known(tol, {"position", "orientation"}, "tolerance")
    position_tol = r.positive(tol, "position", "tolerance", DEFAULT_POSITION_TOLERANCE)
    orientation_tol = r.positive(tol, "orientation", "tolerance", DEFAULT_ORIENTATION_TOLERANCE)
    targets = tuple(r.target(raw, i) for i, raw in enumerate(r.tables(doc, "target")))
    grids = tuple(r.grid(raw, i, position_tol) for i, raw in enumerate(r.tables(doc, "grid")))
    paths = tuple(r.path(raw, i) for i, raw in enumerate(r.tables(doc, "path")))
    regions = tuple(r.region(raw, i) for i, raw in enumerate(r.tables(doc, "region")))
    for kind, items in (("target", targets), ("grid", grids), ("path", paths), ("region", regions)):
        names = [item.name for item in items]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise r.fail(kind, f"name {twice[0]!r} is used twice")
    return TaskTable(source, position_tol, orientation_tol, targets, grids, paths, regions)


class _Reader(FieldReader):
    """The task table's fields."""

    def tables(self, doc: Mapping[str, Any], key: str) -> list[Any]:
        raw = doc.get(key, [])
        if not isinstance(raw, list):
            raise self.fail(key, f"expected [[{key}]] tables")
        return raw

    def number(self, value: Any, where: str) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(where, f"expected a number, got {value!r}")
        if not (math.isfinite(value) and abs(value) <= MAX_COORDINATE):
            raise self.fail(where, f"{value!r} is not a finite number within {MAX_COORDINATE:g}")
        return float(value)

    def positive(self, table: Mapping[str, Any], key: str, where: str, default: float) -> float:
        if key not in table:
            return default
        value = self.number(table[key], f"{where}.{key}")
        if not value > 0:
            raise self.fail(f"{where}.{key}", f"must be > 0, got {value!r}")
        return value

    def vec3(self, table: Mapping[str, Any], key: str, where: str) -> tuple[float, float, float]:
        value = table.get(key)
        if not (isinstance(value, list) and len(value) == 3):
            raise self.fail(f"{where}.{key}", f"expected 3 numbers [m], got {value!r}")
        x, y, z = (self.number(v, f"{where}.{key}") for v in value)
        return (x, y, z)

    def axis(self, table: Mapping[str, Any], key: str, where: str) -> tuple[float, ...]:
        value = table.get(key)
        if not (isinstance(value, list) and value):
            raise self.fail(
                f"{where}.{key}", f"expected a non-empty list of numbers, got {value!r}"
            )
        return tuple(self.number(v, f"{where}.{key}") for v in value)

    def rotation(self, value: Any, where: str) -> tuple[tuple[float, float, float], ...]:
        rows = value if isinstance(value, list) else None
        if not (rows and len(rows) == 3 and all(isinstance(r, list) and len(r) == 3 for r in rows)):
            raise self.fail(where, f"expected 3 rows of 3 numbers, got {value!r}")
        matrix = np.array([[self.number(v, where) for v in row] for row in rows])
        if not is_rotation(matrix):  # the same test as an IK target's
            raise self.fail(where, "not a proper rotation matrix (R R^T = I, det R = 1)")
        return tuple((float(a), float(b), float(c)) for a, b, c in matrix)

    def entry(self, raw: Any, kind: str, index: int, keys: set[str]) -> tuple[str, str]:
        """An entry's name and where it is (``kind[index] 'name'``), its fields checked."""
        name = raw.get("name") if isinstance(raw, Mapping) else None
        if not (isinstance(name, str) and name.strip()):
            raise self.fail(f"{kind}[{index}]", "missing or empty 'name'")
        where = f"{kind}[{index}] {name!r}"
        self.known(raw, {"name", *keys}, where)
        return name, where

    def steps(self, raw: Mapping[str, Any], where: str) -> tuple[float, float]:
        """A path's or region's spacing [m] and largest step [deg], or their defaults."""
        return (
            self.positive(raw, "spacing", where, DEFAULT_SPACING),
            self.positive(raw, "max_step_deg", where, DEFAULT_MAX_STEP_DEG),
        )

    def target(self, raw: Any, index: int) -> TaskTarget:
        name, where = self.entry(raw, "target", index, {"position", "rotation"})
        rotation = (
            self.rotation(raw["rotation"], f"{where}.rotation") if "rotation" in raw else None
        )
        return TaskTarget(name, self.vec3(raw, "position", where), rotation)

    def grid(self, raw: Any, index: int, default_tolerance: float) -> TaskGrid:
        name, where = self.entry(raw, "grid", index, {"x", "y", "z", "tolerance"})
        x, y, z = (self.axis(raw, key, where) for key in "xyz")
        return TaskGrid(name, x, y, z, self.positive(raw, "tolerance", where, default_tolerance))

    def path(self, raw: Any, index: int) -> TaskPath:
        name, where = self.entry(raw, "path", index, {"start", "end", "spacing", "max_step_deg"})
        start, end = self.vec3(raw, "start", where), self.vec3(raw, "end", where)
        if start == end:
            raise self.fail(where, "start and end are the same point")
        return TaskPath(name, start, end, *self.steps(raw, where))

    def region(self, raw: Any, index: int) -> TaskRegion:
        keys = {"lower", "upper", "spacing", "max_step_deg"}
        name, where = self.entry(raw, "region", index, keys)
        lower, upper = self.vec3(raw, "lower", where), self.vec3(raw, "upper", where)
        if not all(lo < hi for lo, hi in zip(lower, upper, strict=True)):
            raise self.fail(where, f"lower {list(lower)} is not below upper {list(upper)}")
        return TaskRegion(name, lower, upper, *self.steps(raw, where))


def describe_task(spec_path: str | Path) -> str:
    """What the task table beside a spec holds, in a few words, or where it was looked for.

    Raises:
        TaskFormatError: the table exists but is malformed.
    """
    path = task_path_for(spec_path)
    table = find_task(spec_path)
    if table is None:
        return f"none (no `{path}`): the jump check uses a region from the arm's conditioning"
    tables = (table.targets, table.grids, table.paths, table.regions)
    counts = zip(map(len, tables), ("target", "grid", "path", "region"), strict=True)
    held = ", ".join(f"{n} {word}{'s' if n != 1 else ''}" for n, word in counts if n)
    return f"`{path}`: {held or 'empty'}"
