"""`kinematics spec --check`: 0 when the MJCF has the spec kinematics, 1 with the diff, 2 bad input.

Also the pre-commit hook the repository ships for it (.pre-commit-hooks.yaml).
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from arm_kinematics_gate.cli.main import main
from tests.arms import CX4_MJCF, CX4_SPEC, ROOT
from tests.model_edits import edit_in_place, shift_body


@pytest.fixture
def repo(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A robot repository: the CX4's MJCF and reviewed spec in models/, listed in pyproject."""
    models = tmp_path / "models"
    models.mkdir()
    shutil.copy(CX4_MJCF, models / CX4_MJCF.name)
    shutil.copy(CX4_SPEC, models / CX4_SPEC.name)
    (tmp_path / "pyproject.toml").write_text(
        f'[tool.kinematics]\nspecs = ["models/{CX4_SPEC.name}"]\n', encoding="utf-8"
    )
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_check_passes_when_the_mjcf_has_the_spec_kinematics(
    repo: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """With no ARM, the specs of ./pyproject.toml are checked: exit 0, one ok line each."""
    assert main(["spec", "--check"]) == 0
    out = capsys.readouterr().out
    assert re.fullmatch(
        r"ok \S+cx4_a601c.kinematics.toml: \S+ has its kinematics \(6 joints j1, j2, j3, j4, "
        r"j5, j6 -> site 'end_effector'\)\n",
        out,
    ), out


def test_check_fails_on_a_kinematic_edit_printing_what_changed(
    repo: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A 0.1 mm move of link3: exit 1 and the diff, reviewed -> MJCF, with the cure."""
    edit_in_place(repo / "models" / CX4_MJCF.name, shift_body("link3", (0.0, 0.0, 1e-4)))
    assert main(["spec", "--check", f"models/{CX4_SPEC.name}"]) == 1
    out = capsys.readouterr().out
    assert "(1 change(s), reviewed -> MJCF)" in out
    assert "- body 'link3' translation: [0, 0, 0.26] -> [0, 0, 0.2601]" in out
    assert "kinematics init" in out


def test_spec_option_without_arm_names_the_specs_own_arm(
    repo: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--spec SPEC alone (as bench takes it) is ARM SPEC: the same check, the same verdict."""
    spec = f"models/{CX4_SPEC.name}"
    assert main(["spec", "--check", "--spec", spec]) == 0
    by_option = capsys.readouterr().out
    assert main(["spec", "--check", spec]) == 0
    assert by_option == capsys.readouterr().out


def test_mjcf_and_ee_options_replace_what_the_spec_names(
    repo: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """ARM an MJCF with --spec checks it against that spec; --ee replaces the spec's (a change)."""
    other = repo / "copy.xml"
    shutil.copy(repo / "models" / CX4_MJCF.name, other)
    spec = f"models/{CX4_SPEC.name}"
    assert main(["spec", "--check", str(other), "--spec", spec]) == 0
    assert main(["spec", "--check", spec, "--ee", "body:gripper_mount"]) == 1
    assert (
        "end effector name: site 'end_effector' -> body 'gripper_mount'" in capsys.readouterr().out
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["spec", "--check", "missing.toml"], "bad kinematic spec 'missing.toml' at file"),
        (["spec", "--check", "a.toml", "-o", "x.toml"], "--check writes nothing"),
        (["spec", "--check", "m.xml", "--ee", "x"], "--check needs the reviewed spec"),
        (["spec", "--check", "--ee", "x"], "--ee needs ARM (an MJCF file) or --spec SPEC"),
        (["spec"], "extracting a spec needs ARM"),
        (["spec", "m.xml", "--ee", "x", "--spec", "s.toml"], "--spec goes with --check"),
    ],
)
def test_bad_check_input_is_one_line_and_status_2(
    repo: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    """A missing spec or a wrong combination of arguments: one line on stderr, exit 2."""
    try:
        status = main(args)
    except SystemExit as exc:  # argparse's own errors exit from inside parse_args
        status = int(exc.code or 0)
    err = capsys.readouterr().err
    assert status == 2
    assert message in err
    assert err.count("\n") == 1


def test_check_without_specs_anywhere_is_bad_input(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """No ARM and no [tool.kinematics] specs: exit 2 saying how to configure one."""
    monkeypatch.chdir(tmp_path)
    assert main(["spec", "--check"]) == 2
    assert "no arm configured" in capsys.readouterr().err


def hook_fields() -> dict[str, str]:
    """The ``key: value`` lines of the one hook in .pre-commit-hooks.yaml (flat YAML)."""
    text = (ROOT / ".pre-commit-hooks.yaml").read_text(encoding="utf-8")
    lines = [line for line in text.splitlines() if line and not line.startswith("#")]
    return dict(line.lstrip("- ").split(": ", 1) for line in lines)


def test_pre_commit_hook_runs_the_check_on_changed_models_and_specs(
    repo: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The shipped hook's entry is `kinematics spec --check`; its files pattern picks models."""
    hook = hook_fields()
    assert hook["id"] == "kinematics-spec-check"
    assert hook["pass_filenames"] == "false"
    command = hook["entry"].split()
    assert command[0] == "kinematics"
    assert main(command[1:]) == 0
    pattern = re.compile(hook["files"])
    for path in ("models/cx4.xml", "models/cx4.kinematics.toml", "pyproject.toml", "a/b.xml"):
        assert pattern.search(path), path
    for path in ("README.md", "models/mesh.stl", "tests/test_x.py", "notpyproject.toml"):
        assert not pattern.search(path), path
