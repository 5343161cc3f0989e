"""A spec's URDF twin fields survive regeneration, in one canonical form, ignored by the gate.

A user adds ``urdf = "..."`` (and ``urdf_tip``, ``urdf_joints``, ``urdf_base``, ``urdf_tool``,
``urdf_tolerance``) to a reviewed spec once, or has ``kinematics init --urdf`` write them;
``kinematics init --force`` and ``kinematics spec -o`` over it after an intended kinematic change
keep them (and ``mjcf``), written after ``end_effector`` in a fixed order and form, so the same
kinematics and fields always give the same text.
"""

from __future__ import annotations

import contextlib
import io
import os
import random
import shutil
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from arm_kinematics_gate.checks.profiles import check_settings
from arm_kinematics_gate.model.diff import diff_specs
from arm_kinematics_gate.model.extract import extract_spec, load_model
from arm_kinematics_gate.model.spec_file import (
    kept_twin,
    read_spec_file,
    spec_from_toml,
    spec_to_toml,
)
from arm_kinematics_gate.model.twin import Origin, TwinFields, UrdfTwin
from arm_kinematics_gate.readers.pinocchio_reader import pinocchio_available
from tests.arms import CX4_EE, CX4_MJCF, SO101
from tests.cli_runs import run_captured
from tests.model_edits import edit_in_place, shift_body
from tests.nested_runs import run_shipped_check

TWIN_TEXT = (
    "urdf_tool = [0, -0.0, 0.0, 0, 0, 1]\n"
    'urdf_joints = { j2 = "joint_2", j1 = "joint_1" }\n'
    'urdf_tip = "tool0"\n'
    'urdf = "./urdf/../urdf/cx4.urdf"\n'
    "urdf_base = [0.0, 0.0, 0.1, 0.0, 0.0, 3.141592653589793]\n"
)
# The same fields, canonical: after end_effector, in the documented order, the joints in the
# chain's order, floats as their shortest exact text, the path normalised.
CANONICAL = (
    'end_effector = "end_effector"\n'
    'urdf = "urdf/cx4.urdf"\n'
    'urdf_tip = "tool0"\n'
    'urdf_joints = { j1 = "joint_1", j2 = "joint_2" }\n'
    "urdf_base = [0.0, 0.0, 0.1, 0.0, 0.0, 3.141592653589793]\n"
    "urdf_tool = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]\n"
)


def same_twin(a: UrdfTwin | None, b: UrdfTwin | None) -> bool:
    """Whether two twins name the same URDF file, tip, joint mapping and transforms."""
    assert a is not None
    assert b is not None
    return (os.path.normpath(a.urdf), a.tip, dict(a.joints), a.base, a.tool) == (
        os.path.normpath(b.urdf),
        b.tip,
        dict(b.joints),
        b.base,
        b.tool,
    )


def add_by_hand(spec_file: Path, fields: str) -> None:
    """What a user does once: top-level fields added after the spec's header keys."""
    text = spec_file.read_text(encoding="utf-8")
    head, sep, frames = text.partition("\n[[frame]]")
    spec_file.write_text(head + "\n" + fields + sep + frames, encoding="utf-8")


@pytest.fixture
def repo(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A user's repository holding a copy of the CX4 MJCF, as the working directory."""
    (tmp_path / "models").mkdir()
    shutil.copy(CX4_MJCF, tmp_path / "models" / "cx4.xml")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def edit_kinematics(mjcf: Path) -> None:
    """An intended kinematic change: link2 moved 1 mm along z (through MjSpec)."""
    edit_in_place(mjcf, shift_body("link2", (0.0, 0.0, 0.001)))


def test_init_force_after_a_kinematic_change_keeps_the_twin_in_canonical_form(repo: Path) -> None:
    """init, the twin added by hand, an edit, init --force: new kinematics, the same twin."""
    mjcf = Path("models/cx4.xml")
    assert run_captured(["init", str(mjcf), "--ee", CX4_EE])[0] == 0
    spec_file = repo / "models" / "cx4.kinematics.toml"
    add_by_hand(spec_file, TWIN_TEXT)
    before = read_spec_file(spec_file)
    edit_kinematics(repo / mjcf)
    status, out = run_captured(["init", str(mjcf), "--ee", CX4_EE, "--force"])
    assert status == 0
    assert "kept its URDF twin (urdf = 'urdf/cx4.urdf')" in out
    after = read_spec_file(spec_file)
    assert same_twin(after.urdf, before.urdf)
    assert after.mjcf == before.mjcf
    assert CANONICAL in spec_file.read_text(encoding="utf-8")
    # The kinematics are the edited MJCF's: the spec now gates the new arm.
    assert not diff_specs(after.spec, extract_spec(load_model(repo / mjcf), CX4_EE))
    assert diff_specs(before.spec, after.spec)


def test_spec_output_over_an_existing_spec_keeps_its_twin(repo: Path) -> None:
    """spec -o onto a spec with twin fields rewrites the kinematics and keeps the fields."""
    spec_file = repo / "cx4.kinematics.toml"
    assert run_captured(["spec", "models/cx4.xml", "--ee", CX4_EE, "-o", str(spec_file)])[0] == 0
    add_by_hand(spec_file, TWIN_TEXT)
    twin = read_spec_file(spec_file).urdf
    edit_kinematics(repo / "models" / "cx4.xml")
    assert run_captured(["spec", "models/cx4.xml", "--ee", CX4_EE, "-o", str(spec_file)])[0] == 0
    assert same_twin(read_spec_file(spec_file).urdf, twin)
    assert CANONICAL in spec_file.read_text(encoding="utf-8")


def test_regenerating_a_spec_with_malformed_twin_fields_refuses_to_drop_them(repo: Path) -> None:
    """A urdf without urdf_tip: init --force exits 2 naming the field, the file untouched."""
    assert run_captured(["init", "models/cx4.xml", "--ee", CX4_EE])[0] == 0
    spec_file = repo / "models" / "cx4.kinematics.toml"
    add_by_hand(spec_file, 'urdf = "cx4.urdf"\n')
    text = spec_file.read_text(encoding="utf-8")
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        status, _ = run_captured(["init", "models/cx4.xml", "--ee", CX4_EE, "--force"])
    assert status == 2
    assert "urdf_tip" in err.getvalue()
    assert spec_file.read_text(encoding="utf-8") == text


def test_the_gate_and_spec_check_ignore_the_twin_fields(repo: Path) -> None:
    """A spec with twin fields: spec --check exits 0 on its MJCF, 1 naming a kinematic edit."""
    assert run_captured(["init", "models/cx4.xml", "--ee", CX4_EE])[0] == 0
    spec_file = repo / "models" / "cx4.kinematics.toml"
    add_by_hand(spec_file, TWIN_TEXT)
    reviewed = read_spec_file(spec_file)
    assert reviewed.spec == spec_from_toml(spec_to_toml(reviewed.spec))  # twin is not kinematics
    assert run_captured(["spec", "--check", str(spec_file)])[0] == 0
    edit_kinematics(repo / "models" / "cx4.xml")
    status, out = run_captured(["spec", "--check", str(spec_file)])
    assert status == 1
    assert "body 'link2' translation" in out


def as_origin(values: tuple[float, ...]) -> Origin:
    """Six numbers as an origin (x y z roll pitch yaw)."""
    x, y, z, roll, pitch, yaw = (float(v) for v in values)
    return (x, y, z, roll, pitch, yaw)


origins = st.tuples(*[st.floats(-10, 10, allow_nan=False) | st.integers(-3, 3)] * 6)
names = st.from_regex(r"[A-Za-z][A-Za-z0-9_. -]{0,8}", fullmatch=True)


@check_settings(max_examples=25)
@given(
    joints=st.dictionaries(st.sampled_from(["j1", "j2", "j3", "j4", "j5", "j6"]), names),
    base=st.none() | origins,
    tool=st.none() | origins,
    tip=names,
    order=st.randoms(use_true_random=False),
)
def test_twin_fields_round_trip_and_give_one_text_however_they_were_written(
    tmp_path_factory: pytest.TempPathFactory,
    joints: dict[str, str],
    base: tuple[float, ...] | None,
    tool: tuple[float, ...] | None,
    tip: str,
    order: random.Random,
) -> None:
    """Any twin fields, keys in any order: kept exactly, written as one canonical text."""
    folder = tmp_path_factory.mktemp("twin")
    spec = extract_spec(load_model(CX4_MJCF), CX4_EE)
    pairs = list(joints.items())
    order.shuffle(pairs)
    twin = UrdfTwin(
        urdf=folder / "cx4.urdf",
        tip=tip,
        joints=tuple(pairs),
        base=None if base is None else as_origin(base),
        tool=None if tool is None else as_origin(tool),
    )
    path = folder / "arm.kinematics.toml"
    text = spec_to_toml(spec, mjcf="cx4.xml", twin=TwinFields("cx4.urdf", twin))
    path.write_text(text, encoding="utf-8")
    read = read_spec_file(path)
    assert read.urdf is not None
    assert dict(read.urdf.joints) == joints
    assert (read.urdf.urdf, read.urdf.tip, read.urdf.base, read.urdf.tool) == (
        twin.urdf,
        tip,
        twin.base,
        twin.tool,
    )
    kept = kept_twin(path)
    assert kept is not None
    # Written again from what was read: the same text (the order of the joints given is gone).
    assert spec_to_toml(read.spec, mjcf="cx4.xml", twin=kept) == text
    assert "-0.0," not in text
    assert "-0.0]" not in text


def test_init_fits_the_twins_tool_turn_and_the_shipped_check_passes_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, nested_pytester: pytest.Pytester
) -> None:
    """SO101's exported URDF: init writes the twin, its tool's quarter turn fitted and snapped.

    The spec's urdf_tolerance is what the URDF readers then hold it to, and their figures
    record; init --force without --urdf keeps the fields (not the comment saying they were
    fitted: that was for the first review).
    """
    shutil.copytree(SO101.mjcf.parent, tmp_path / "so101")
    monkeypatch.chdir(tmp_path)
    mjcf = f"so101/{SO101.mjcf.name}"
    urdf = ["--urdf", "so101/so101_new_calib.urdf", "--tip", "gripper_frame_link"]
    status, out = run_captured(
        ["init", mjcf, "--ee", SO101.end_effector, *urdf, "--tolerance", "1e-5", "5e-5"]
    )
    assert status == 0
    assert "the URDF twin agrees with the MJCF to 1e-05 m, 5e-05 rad" in out
    spec_file = tmp_path / "so101" / "so101_new_calib_kinematic.kinematics.toml"
    text = spec_file.read_text(encoding="utf-8")
    fields = (
        'urdf = "so101_new_calib.urdf"\nurdf_tip = "gripper_frame_link"\n'
        "# fitted by kinematics init: xyz [0, 0, 0] rpy [0, 1.5708, 0] (turn 1.5708 rad about "
        "[0, 1, 0]), snapped to the clean value within tolerance; review it\n"
        "urdf_tool = [0.0, 0.0, 0.0, 0.0, 1.5707963267948966, 0.0]\n"
        "urdf_tolerance = [1e-05, 5e-05]\n"
    )
    assert fields in text
    junit = tmp_path / "junit.xml"
    result = run_shipped_check(
        nested_pytester,
        "test_readers.py",
        f"--spec={spec_file}",
        "-k",
        "urdf",
        f"--junitxml={junit}",
    )
    ran = 4 if pinocchio_available() else 2
    assert result.parseoutcomes().get("passed") == ran, result.stdout.str()
    assert 'name="ikpy_urdf_tolerance" value="1e-05 m, 5e-05 rad"' in junit.read_text(
        encoding="utf-8"
    )
    assert run_captured(["init", mjcf, "--ee", SO101.end_effector, "--force"])[0] == 0
    kept = spec_file.read_text(encoding="utf-8")
    assert fields.replace(fields.splitlines(keepends=True)[2], "") in kept
    assert "fitted by" not in kept
