"""Kinematic edits of the MJCF trip the gate with a message naming them; cosmetic edits do not.

Each case edits a copy of the model through ``mujoco.MjSpec`` (never by rewriting XML text).
The category checks compile the edited copy in memory and diff it against the committed spec.
The end-to-end checks write copies to files and run pytest on them as a user would; MuJoCo's
XML writer keeps only 6 significant digits, so those compare an edited file with an unedited
file written the same way (and a spec generated from it), never with the original model.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import mujoco
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks import test_spec_gate as spec_gate
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.errors import UnknownEndEffectorError
from arm_kinematics_gate.model.diff import angle_unit_hint, diff_specs, format_diff
from arm_kinematics_gate.model.effect import tcp_effect
from arm_kinematics_gate.model.extract import extract_spec
from arm_kinematics_gate.model.spec_file import load_spec, read_spec_file
from tests.arms import CX4_SPEC, ROOT
from tests.model_edits import (
    add_visual_geom,
    delete_site,
    edited,
    edited_spec,
    lose_angle_unit,
    set_attr,
    shift_body,
    shift_limit,
    shift_reference,
    shift_site,
    turn_body,
    write_copy,
    written_in_degrees,
)
from tests.nested_runs import run_shipped_check

KINEMATIC_EDITS = {
    "body offset 0.1 mm": (shift_body("link3", (1e-4, 0, 0)), "body 'link3' translation"),
    "body offset 0.1 mm sideways": (shift_body("link5", (0, 1e-4, 0)), "body 'link5' translation"),
    "joint axis": (set_attr("joint", "j4", "axis", [0, 0, 1]), "joint 'j4' (body 'link4') axis"),
    "frame rotation 0.1 deg": (turn_body("link2", 0.1, (1, 0, 0)), "body 'link2' rotation"),
    "joint range": (
        shift_limit("j2", upper=True, delta_rad=6.29e-4),
        "joint 'j2' (body 'link2') range",
    ),
    "tool offset": (shift_body("gripper_mount", (0, 0, 1e-4)), "body 'gripper_mount' translation"),
    "TCP offset": (shift_site("end_effector", (-1e-4, 0, 0)), "site 'end_effector' translation"),
    "angle unit": (lose_angle_unit, "joint 'j1' (body 'link1') range"),
    "joint type": (
        set_attr("joint", "j3", "type", mujoco.mjtJoint.mjJNT_SLIDE),
        "joint 'j3' (body 'link3') type",
    ),
    "joint reference": (shift_reference("j6", 0.5), "joint 'j6' (body 'link6') reference"),
}

COSMETIC_EDITS = {
    "geom size": set_attr("geom", "upper_arm", "size", [0.05, 0, 0]),
    "geom colour": set_attr("geom", "forearm", "rgba", [1, 0, 0, 1]),
    "extra visual geom": add_visual_geom,
    "joint damping": set_attr("joint", "j3", "damping", [5.0, 0, 0]),
    "body mass": set_attr("body", "link2", "mass", 3.5),
    "body inertia": set_attr("body", "link4", "inertia", [0.002, 0.005, 0.005]),
    "sub-tolerance offset 1e-10 m": shift_body("link3", (1e-10, 0, 0)),
}


@pytest.mark.parametrize("case", list(KINEMATIC_EDITS))
def test_kinematic_edit_fails_the_gate_naming_what_changed(case: str) -> None:
    """A kinematic edit of the MJCF shows in the diff, naming the element and quantity."""
    edit, expected = KINEMATIC_EDITS[case]
    message = format_diff(diff_specs(load_spec(CX4_SPEC), edited_spec(edit)))
    assert expected in message, message


def test_removed_end_effector_site_is_named_with_the_valid_choices() -> None:
    """Deleting the TCP site fails extraction with an error naming it and listing the bodies."""
    with pytest.raises(UnknownEndEffectorError, match=r"'end_effector'.*bodies: .*'gripper_mount'"):
        edited_spec(delete_site)


@pytest.mark.parametrize("case", list(COSMETIC_EDITS))
def test_cosmetic_edit_passes_the_gate(case: str) -> None:
    """Looks, dynamics and round-off-sized edits leave the kinematic spec unchanged."""
    changes = diff_specs(load_spec(CX4_SPEC), edited_spec(COSMETIC_EDITS[case]))
    assert not changes, format_diff(changes)


@pytest.fixture
def reviewed_copy(tmp_path: Path) -> Path:
    """An unedited copy of the model written by MuJoCo, and its spec made by the CLI."""
    spec = tmp_path / "copy.kinematics.toml"
    copy = write_copy(tmp_path / "copy.xml")
    assert main(["spec", str(copy), "--ee", "end_effector", "-o", str(spec)]) == 0
    return spec


def run_suite_gate(pytester: pytest.Pytester, mjcf: Path, spec: Path) -> pytest.RunResult:
    """Run the suite's gate test on ``mjcf`` as a user would."""
    return run_shipped_check(
        pytester,
        "test_spec_gate.py",
        "--mjcf",
        str(mjcf),
        "--ee",
        "end_effector",
        "--spec",
        str(spec),
    )


def test_pytest_fails_on_an_edited_model_file_and_prints_old_and_new_values(
    tmp_path: Path, reviewed_copy: Path, nested_pytester: pytest.Pytester
) -> None:
    """End to end: `pytest --mjcf edited.xml` exits 1 and prints the reviewed and new offsets."""
    mjcf = write_copy(tmp_path / "edited.xml", shift_body("link3", (1e-4, 0, 0)))
    result = run_suite_gate(nested_pytester, mjcf, reviewed_copy)
    assert result.ret == 1, result.stdout.str()
    result.stdout.fnmatch_lines(
        ["*body 'link3' translation: [[]0, 0, 0.26] -> [[]0.0001, 0, 0.26]*"]
    )


def test_pytest_fails_on_a_model_file_without_its_tcp_site(
    tmp_path: Path, reviewed_copy: Path, nested_pytester: pytest.Pytester
) -> None:
    """End to end: removing the end-effector site fails pytest with an error naming it."""
    result = run_suite_gate(
        nested_pytester, write_copy(tmp_path / "no_site.xml", delete_site), reviewed_copy
    )
    assert result.ret == 1, result.stdout.str()
    result.stdout.fnmatch_lines(["*unknown end effector 'end_effector'; sites: (none)*"])


def test_pytest_passes_on_a_cosmetically_edited_model_file(
    tmp_path: Path, reviewed_copy: Path, nested_pytester: pytest.Pytester
) -> None:
    """End to end: `pytest --mjcf recoloured.xml` passes the gate."""
    mjcf = write_copy(tmp_path / "recoloured.xml", COSMETIC_EDITS["geom colour"])
    result = run_suite_gate(nested_pytester, mjcf, reviewed_copy)
    assert result.ret == 0, result.stdout.str()


def test_angle_unit_change_is_named_as_such() -> None:
    """Losing angle="radian" is reported as a unit change, not just as six range edits."""
    hint = angle_unit_hint(load_spec(CX4_SPEC), edited_spec(lose_angle_unit))
    assert hint is not None
    now = "radians" if written_in_degrees() else "degrees"
    assert f"read as {now}" in hint


# `kinematics diff` on the same categories: what changed, and how far it moves the TCP.
# Exact TCP effects: a translated body moves the TCP by the translation's length everywhere,
# a turned frame turns it by the frame's angle everywhere, a reference shift of the last joint
# turns it by the shift about that joint's axis.
EXACT_EFFECTS = {
    "body offset 0.1 mm": ("position", 1e-4),
    "body offset 0.1 mm sideways": ("position", 1e-4),
    "tool offset": ("position", 1e-4),
    "TCP offset": ("position", 1e-4),
    "frame rotation 0.1 deg": ("rotation", math.radians(0.1)),
    "joint reference": ("rotation", 0.5),
}


@pytest.mark.parametrize("case", list(KINEMATIC_EDITS))
def test_diff_names_a_kinematic_edit_and_its_tcp_effect(case: str) -> None:
    """Every kinematic edit moves or turns the TCP, or moves a range; sizes are exact."""
    edit, expected = KINEMATIC_EDITS[case]
    reviewed, edited = load_spec(CX4_SPEC), edited_spec(edit)
    effect = tcp_effect(reviewed, edited, samples=256)
    assert expected in format_diff(diff_specs(reviewed, edited))
    assert effect.moves_tcp or effect.ranges, str(effect)
    if case in EXACT_EFFECTS:
        kind, size = EXACT_EFFECTS[case]
        assert getattr(effect, kind) == pytest.approx(size, rel=1e-9), str(effect)
    if case == "joint range":
        assert not effect.moves_tcp
        assert [(r.joint, r.verdict) for r in effect.ranges] == [("j2", "grew")]
    if case == "angle unit":
        # Radians read as degrees shrink every range; degrees read as radians grow them.
        verdict = "grew" if written_in_degrees() else "shrank"
        assert {r.verdict for r in effect.ranges} == {verdict}


def test_diff_of_two_model_files_prints_the_change_and_the_tcp_effect(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`kinematics diff old.xml new.xml` exits 1 naming the offset and the 0.1 mm TCP effect."""
    old = write_copy(tmp_path / "old.xml")
    new = write_copy(tmp_path / "new.xml", shift_body("link3", (1e-4, 0, 0)))
    assert main(["diff", str(old), str(new), "--ee", "end_effector"]) == 1
    out = capsys.readouterr().out
    assert "body 'link3' translation: [0, 0, 0.26] -> [0.0001, 0, 0.26]" in out
    assert "TCP effect: the TCP moves up to 0.0001 m" in out


@pytest.mark.parametrize("case", list(COSMETIC_EDITS))
def test_diff_of_a_cosmetic_edit_reports_no_change(
    case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`kinematics diff` on a look, dynamics or round-off edit exits 0: no kinematic change."""
    old = write_copy(tmp_path / "old.xml")
    new = write_copy(tmp_path / "new.xml", COSMETIC_EDITS[case])
    assert main(["diff", str(old), str(new), "--ee", "end_effector", "--json"]) == 0
    fields = json.loads(capsys.readouterr().out)
    assert (fields["changed"], fields["changes"], fields["tcp_effect"]) == (False, [], None)


def test_diff_of_the_reviewed_spec_and_its_model_reports_no_change() -> None:
    """A spec and the MJCF it was made from: no change (exit 0)."""
    assert (
        main(
            [
                "diff",
                str(CX4_SPEC),
                str(ROOT / "models" / "cx4_a601c_simulation.xml"),
                "--ee",
                "end_effector",
            ]
        )
        == 0
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["missing.xml", "missing.xml", "--ee", "end_effector"], "no such file"),
        ([str(ROOT / "models" / "cx4_a601c_simulation.xml")] * 2, "name its end effector"),
    ],
)
def test_diff_bad_input_exits_two(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A missing file, or an MJCF without --ee: one line, exit 2."""
    assert main(["diff", *args]) == 2
    assert message in capsys.readouterr().err


def test_gate_failure_carries_the_tcp_effect() -> None:
    """The spec gate's failure message says how far the edit moves the TCP."""
    model = edited(shift_body("link3", (1e-4, 0, 0))).compile()
    # The gate reads only the arm's file name and spec: no FK back end needs building.
    arm = Arm(Path("edited.xml"), model, extract_spec(model, "end_effector"))
    with pytest.raises(pytest.fail.Exception, match=r"TCP effect: the TCP moves up to 0.0001 m"):
        spec_gate.test_mjcf_kinematics_match_the_reviewed_spec(arm, read_spec_file(CX4_SPEC))
