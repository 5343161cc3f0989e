"""[tool.kinematics] in a pyproject.toml: reading the arms, and init's edit of the file."""

from __future__ import annotations

import re
import shutil
import tomllib
from pathlib import Path

import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.config import ArmConfig, add_spec_to_pyproject, read_pyproject
from arm_kinematics_gate.errors import ArgumentError, ConfigError
from arm_kinematics_gate.table import has_arm_table
from tests.arms import CX4_MJCF, CX4_SPEC

HOST = """# The host project's own configuration: every byte of it must survive.
[project]
name = "robot"   # keep this comment
dependencies = ["numpy"]

[tool.ruff]
line-length = 99
"""


def test_arms_are_the_listed_specs_named_by_their_stems(tmp_path: Path) -> None:
    """Each listed spec is one arm, named by its file stem, its path relative to the file."""
    path = tmp_path / "pyproject.toml"
    path.write_text('[tool.kinematics]\nspecs = ["m/a.kinematics.toml", "b.toml"]\n')
    assert read_pyproject(path) == (
        ArmConfig(tmp_path / "m" / "a.kinematics.toml", name="a"),
        ArmConfig(tmp_path / "b.toml", name="b"),
    )


def test_clashing_stems_are_named_by_their_folders(tmp_path: Path) -> None:
    """Two specs of one stem in different folders get distinct names."""
    path = tmp_path / "pyproject.toml"
    path.write_text(
        '[tool.kinematics]\nspecs = ["left/arm.kinematics.toml", "right/arm.kinematics.toml"]\n'
    )
    assert [case.name for case in read_pyproject(path)] == ["left-arm", "right-arm"]


def test_no_file_or_no_table_means_no_arm(tmp_path: Path) -> None:
    """A repository without the table configures nothing (the plugin then adds nothing)."""
    assert read_pyproject(tmp_path / "pyproject.toml") == ()
    (tmp_path / "pyproject.toml").write_text(HOST)
    assert read_pyproject(tmp_path / "pyproject.toml") == ()


@pytest.mark.parametrize(
    ("text", "has_table"),
    [
        (None, False),
        (HOST.encode(), False),
        (b'[tool.kinematics]\nspecs = ["a.toml"]\n', True),
        (b"[tool]\nkinematics = 1\n", True),
        (b'tool = "x"\n', True),
        (b"[tool.kinematics\n", True),
        (b"\xff", True),
    ],
)
def test_the_plugins_shortcut_never_hides_an_arm_or_an_error(
    tmp_path: Path, text: bytes | None, has_table: bool
) -> None:
    """has_arm_table is False only where reading the file gives no arm and no error."""
    path = tmp_path / "pyproject.toml"
    if text is not None:
        path.write_bytes(text)
    assert has_arm_table(path) is has_table
    if not has_table:
        assert read_pyproject(path) == ()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[tool.kinematics\n", "not valid TOML"),
        ('tool = "x"\n', "must be a table"),
        ('[tool.kinematics]\nspecs = "a.toml"\n', "must be a list of spec file paths"),
        ("[tool.kinematics]\nspecs = [1]\n", "must be a list of spec file paths"),
        ('[tool.kinematics]\nspec = ["a.toml"]\n', "unknown key(s) 'spec'; valid: 'specs'"),
        ('[tool.kinematics]\nspecs = ["a.toml", "./a.toml"]\n', "twice"),
    ],
)
def test_a_malformed_table_is_a_config_error_naming_the_key(
    tmp_path: Path, text: str, message: str
) -> None:
    """Wrong types, unknown keys and duplicates are refused, naming the file and the key."""
    (tmp_path / "pyproject.toml").write_text(text)
    with pytest.raises(ConfigError, match=r"pyproject\.toml") as info:
        read_pyproject(tmp_path / "pyproject.toml")
    assert message in str(info.value)


def test_a_spec_names_its_arm_and_the_options_win(tmp_path: Path) -> None:
    """Arm.configured takes MJCF and end effector from the spec unless the config replaces them."""
    arm = Arm.configured(ArmConfig(CX4_SPEC))
    assert (arm.mjcf.resolve(), arm.spec.end_effector) == (CX4_MJCF, "end_effector")
    assert (arm.name, arm.reviewed is not None) == ("cx4_a601c", True)
    copy = Path(shutil.copy(CX4_MJCF, tmp_path / "x.xml"))
    other = Arm.configured(ArmConfig(CX4_SPEC, copy, "site:end_effector", name="cx4"))
    assert (other.mjcf, other.spec.end_effector_kind, other.name) == (copy, "site", "cx4")


@pytest.mark.parametrize(
    ("mjcf", "end_effector", "message"),
    [
        (Path("arm.xml"), None, "the MJCF file 'arm.xml' needs its end effector: --ee NAME"),
        (None, "tcp", "--ee 'tcp' needs the arm's MJCF file"),
        (None, None, "name an arm: its spec file, or an MJCF file and --ee NAME"),
    ],
)
def test_an_arm_without_a_spec_needs_both_its_mjcf_and_its_end_effector(
    mjcf: Path | None, end_effector: str | None, message: str
) -> None:
    """ArmConfig refuses an arm that names neither a spec nor both of MJCF and end effector."""
    with pytest.raises(ArgumentError, match=re.escape(message)):
        ArmConfig(None, mjcf, end_effector)


def test_init_creates_the_file_when_there_is_none(tmp_path: Path) -> None:
    """No pyproject.toml: one holding just the table is written."""
    path = tmp_path / "pyproject.toml"
    assert add_spec_to_pyproject(path, tmp_path / "models" / "a.kinematics.toml")
    assert path.read_text() == '[tool.kinematics]\nspecs = ["models/a.kinematics.toml"]\n'


def test_init_appends_the_table_keeping_every_byte_of_the_file(tmp_path: Path) -> None:
    """The host's file is kept byte for byte: the table is appended after it."""
    path = tmp_path / "pyproject.toml"
    path.write_text(HOST)
    assert add_spec_to_pyproject(path, tmp_path / "a.kinematics.toml")
    text = path.read_text()
    assert text.startswith(HOST)
    assert text[len(HOST) :] == '\n[tool.kinematics]\nspecs = ["a.kinematics.toml"]\n'


@pytest.mark.parametrize(
    ("specs", "after"),
    [
        ('specs = ["a.toml"]', 'specs = ["a.toml", "b.toml"]'),
        ("specs = []", 'specs = ["b.toml"]'),
        ('specs = [\n    "a.toml",\n]', 'specs = [\n    "a.toml",\n    "b.toml",\n]'),
    ],
)
def test_init_extends_an_existing_specs_array_in_place(
    tmp_path: Path, specs: str, after: str
) -> None:
    """An existing array gains the new entry in its own style; nothing else changes."""
    path = tmp_path / "pyproject.toml"
    path.write_text(f"{HOST}\n[tool.kinematics]\n{specs}\n\n[tool.other]\nx = 1\n")
    assert add_spec_to_pyproject(path, tmp_path / "b.toml")
    assert path.read_text() == f"{HOST}\n[tool.kinematics]\n{after}\n\n[tool.other]\nx = 1\n"


def test_init_of_a_listed_spec_changes_nothing(tmp_path: Path) -> None:
    """A spec listed already (under any spelling of its path) is not listed twice."""
    path = tmp_path / "pyproject.toml"
    path.write_text('[tool.kinematics]\nspecs = ["./m/../a.toml"]\n')
    assert not add_spec_to_pyproject(path, tmp_path / "a.toml")
    assert path.read_text() == '[tool.kinematics]\nspecs = ["./m/../a.toml"]\n'


def test_a_table_in_another_form_is_left_for_the_user_to_edit(tmp_path: Path) -> None:
    """Dotted keys are not rewritten: the error says what to add by hand, the file stays."""
    path = tmp_path / "pyproject.toml"
    path.write_text('tool.kinematics.specs = ["a.toml"]\n')
    with pytest.raises(ConfigError, match=r"add 'b\.toml' to \[tool\.kinematics\] specs by hand"):
        add_spec_to_pyproject(path, tmp_path / "b.toml")
    assert tomllib.loads(path.read_text()) == {"tool": {"kinematics": {"specs": ["a.toml"]}}}
