"""The arms a repository checks: ``[tool.kinematics]`` in its ``pyproject.toml``.

A repository names its arms by their reviewed spec files, and nothing else::

    [tool.kinematics]
    specs = ["models/ur5e.kinematics.toml", "models/ur5e_gripper.kinematics.toml"]

Each spec file names the MJCF it belongs to and the end effector (see
:mod:`arm_kinematics_gate.model.spec_file`), so a spec alone names an arm. Paths are relative to
the ``pyproject.toml``. An :class:`ArmConfig` is an arm as the user names it, here, on the
command line or in the plugin's options; loading it (reading the spec file, compiling the MJCF)
is :meth:`arm_kinematics_gate.arm.Arm.configured`, deferred to the checks of that arm, so a
missing or broken spec fails those checks, never the collection of somebody else's tests.
"""

from __future__ import annotations

import os
import re
import tomllib
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from arm_kinematics_gate.errors import ArgumentError, ConfigError
from arm_kinematics_gate.files import write_atomic
from arm_kinematics_gate.table import SPECS_KEY, TABLE

# The file name ending of a reviewed spec: ``<arm>.kinematics.toml``.
SPEC_SUFFIX = ".kinematics.toml"


@dataclass(frozen=True)
class ArmConfig:
    """An arm as the user names it: its reviewed spec file, or an MJCF file and end effector.

    The spec names its MJCF and end effector; an ``mjcf`` or ``end_effector`` given beside a
    spec replaces the spec's (``--mjcf`` / ``--ee``). An MJCF without a spec gates nothing.

    Attributes:
        spec: the reviewed spec file, or None.
        mjcf: the MJCF file, when there is no spec or it replaces the spec's.
        end_effector: site or body name, when there is no spec or it replaces the spec's.
        name: short name, unique among the configured arms (every check's test id carries it);
            by default the spec's file stem, else the MJCF's.

    Raises:
        ArgumentError: neither a spec nor both an MJCF and an end effector.
    """

    spec: Path | None = None
    mjcf: Path | None = None
    end_effector: str | None = None
    name: str = ""

    def __post_init__(self) -> None:
        if self.spec is None and (self.mjcf is None or self.end_effector is None):
            raise ArgumentError(_incomplete(self.mjcf, self.end_effector))
        if not self.name:
            stem = spec_stem(self.spec) if self.spec is not None else (self.mjcf or Path()).stem
            object.__setattr__(self, "name", stem)

    @classmethod
    def from_options(
        cls, spec: Path | None, mjcf: Path | None, end_effector: str | None
    ) -> ArmConfig | None:
        """The arm ``--spec`` / ``--mjcf`` / ``--ee`` name, or None when none of them is given.

        Raises:
            ArgumentError: they name no whole arm (see the class).
        """
        if spec is None and mjcf is None and end_effector is None:
            return None
        return cls(spec, mjcf, end_effector)

    def pytest_args(self) -> list[str]:
        """The plugin's options naming this arm in a child pytest run: ``--spec=...`` etc.

        Paths are as given (the child runs in the same folder, and its messages then name the
        files as the user wrote them); each option is one token: a separate value would look
        like a test path to pytest's first pass over the arguments, before the plugin declares
        them.
        """
        options = {"spec": self.spec, "mjcf": self.mjcf, "ee": self.end_effector}
        return [f"--{name}={value}" for name, value in options.items() if value is not None]


def _incomplete(mjcf: Path | None, end_effector: str | None) -> str:
    """What an arm without a spec lacks."""
    if mjcf is not None:
        return (
            f"the MJCF file {str(mjcf)!r} needs its end effector: --ee NAME (or name the arm "
            "by its spec file, which names both)"
        )
    if end_effector is not None:
        return (
            f"--ee {end_effector!r} needs the arm's MJCF file (or its spec file, which names both)"
        )
    return "name an arm: its spec file, or an MJCF file and --ee NAME"


def read_pyproject(path: Path) -> tuple[ArmConfig, ...]:
    """The arms listed in ``[tool.kinematics] specs`` of a ``pyproject.toml``.

    Args:
        path: the ``pyproject.toml``; spec paths in it are relative to its folder.

    Returns:
        One case per listed spec, in order; empty when the file or the table is absent.

    Raises:
        ConfigError: the file is not TOML, or ``specs`` is not a list of paths.
    """
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return ()
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(path, "file", f"cannot read it ({exc})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(path, "file", f"not valid TOML ({exc})") from None
    tool = doc.get("tool", {})
    if not isinstance(tool, dict):
        raise ConfigError(path, "tool", "must be a table")
    table = tool.get(TABLE)
    if table is None:
        return ()
    if not isinstance(table, dict):
        raise ConfigError(path, f"tool.{TABLE}", "must be a table")
    unknown = sorted(set(table) - {SPECS_KEY})
    if unknown:
        raise ConfigError(
            path, f"tool.{TABLE}", f"unknown key(s) {', '.join(map(repr, unknown))}; valid: 'specs'"
        )
    specs = table.get(SPECS_KEY, [])
    if not (isinstance(specs, list) and all(isinstance(s, str) and s.strip() for s in specs)):
        raise ConfigError(
            path, f"tool.{TABLE}.{SPECS_KEY}", f"must be a list of spec file paths, got {specs!r}"
        )
    paths = [path.parent / s for s in specs]
    duplicated = sorted(s for s, n in Counter(p.resolve() for p in paths).items() if n > 1)
    if duplicated:
        raise ConfigError(path, f"tool.{TABLE}.{SPECS_KEY}", f"lists {duplicated[0]} twice")
    names = arm_names(paths, path.parent)
    return tuple(ArmConfig(spec, name=name) for name, spec in zip(names, paths, strict=True))


def spec_stem(path: str | Path) -> str:
    """``ur5e`` for ``models/ur5e.kinematics.toml`` (``arm`` for ``arm.toml``)."""
    name = Path(path).name
    for suffix in (SPEC_SUFFIX, ".toml"):
        if name.endswith(suffix) and len(name) > len(suffix):
            return name[: -len(suffix)]
    return name


def arm_names(specs: Sequence[Path], root: Path) -> list[str]:
    """Short names of arms by their spec files: the stem, or the relative path where stems clash.

    Args:
        specs: the spec files.
        root: the folder the paths are shown relative to when two stems are equal.
    """
    stems = [spec_stem(p) for p in specs]
    counts, top = Counter(stems), root.resolve()
    names = []
    for path, stem in zip(specs, stems, strict=True):
        if counts[stem] > 1:
            folder = path.resolve().parent
            where = folder.relative_to(top) if folder.is_relative_to(top) else folder
            stem = f"{where.as_posix()}/{stem}".replace("/", "-").strip("-")
        names.append(stem)
    return names


def add_spec_to_pyproject(pyproject: Path, spec: Path) -> bool:
    """List a spec file in ``[tool.kinematics] specs``, keeping every other byte of the file.

    The file is created when missing, the table appended when absent, and the path added to
    the end of an existing ``specs`` array; the edited text is read back and must hold exactly
    the old document plus the new entry, or nothing is written.

    Args:
        pyproject: the ``pyproject.toml`` to edit.
        spec: the spec file (recorded relative to the pyproject's folder, ``/``-separated).

    Returns:
        True when the file changed, False when the spec was listed already.

    Raises:
        ConfigError: the file is not TOML, or its ``[tool.kinematics]`` is written in a form
            (inline table, dotted keys, a multi-line array with comments after the last entry)
            this edit does not rewrite; the message says what to add by hand.
        OutputError: the file cannot be written.
    """
    entry = Path(os.path.relpath(spec.resolve(), pyproject.resolve().parent)).as_posix()
    old = pyproject.read_text(encoding="utf-8") if pyproject.exists() else ""
    listed = read_pyproject(pyproject) if old else ()  # refuses a file that is not TOML
    if any(case.spec is not None and case.spec.resolve() == spec.resolve() for case in listed):
        return False
    doc = tomllib.loads(old)
    by_hand = f"add {entry!r} to [tool.kinematics] specs by hand"
    table = doc.get("tool", {}).get(TABLE)
    if table is None:
        separator = "" if not old else ("\n" if old.endswith("\n") else "\n\n")
        new: str | None = f'{old}{separator}[tool.{TABLE}]\n{SPECS_KEY} = ["{entry}"]\n'
    else:
        new = _append_to_specs(old, entry)
    if new is None:
        raise ConfigError(pyproject, f"tool.{TABLE}", f"cannot edit it in place: {by_hand}")
    # The old document with the entry appended, and nothing else, or nothing is written.
    tool = doc.setdefault("tool", {})
    tool[TABLE] = {**(table or {}), SPECS_KEY: [*(table or {}).get(SPECS_KEY, []), entry]}
    if tomllib.loads(new) != doc:
        raise ConfigError(pyproject, f"tool.{TABLE}", f"the edit would change more: {by_hand}")
    write_atomic(pyproject, new)
    return True


_TABLE_HEADER = re.compile(rf"^\[tool\.{TABLE}\][ \t]*(#[^\n]*)?$", re.M)
_NEXT_HEADER = re.compile(r"^\[", re.M)
_SPECS_ARRAY = re.compile(rf"^{SPECS_KEY}[ \t]*=[ \t]*\[(?P<body>[^\]]*)\]", re.M)


def _append_to_specs(text: str, entry: str) -> str | None:
    """``text`` with ``entry`` added to the ``specs`` array of its ``[tool.kinematics]`` header.

    None when the table is not written as a ``[tool.kinematics]`` header or its ``specs`` is
    not a plain array this can extend.
    """
    header = _TABLE_HEADER.search(text)
    if header is None:
        return None
    following = _NEXT_HEADER.search(text, header.end())
    end = len(text) if following is None else following.start()
    section = text[header.end() : end]
    array = _SPECS_ARRAY.search(section)
    quoted = f'"{entry}"'
    if array is None:
        # No specs key yet: it goes right under the header.
        at = header.end()
        return f"{text[:at]}\n{SPECS_KEY} = [{quoted}]{text[at:]}"
    body = array.group("body")
    if "#" in body:
        return None
    stripped = body.rstrip()
    comma = "" if stripped.endswith(",") else ","
    if not stripped.strip():
        new_body = quoted
    elif "\n" in body:
        indent = re.search(r"\n([ \t]*)\S", body)
        new_body = f"{stripped}{comma}\n{indent.group(1) if indent else '    '}{quoted},\n"
    else:
        new_body = f"{stripped}{comma} {quoted}"
    at = header.end()
    return text[: at + array.start("body")] + new_body + text[at + array.end("body") :]
