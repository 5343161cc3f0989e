"""``kinematics readers``: exit 0 when every reader agrees, 1 when one disagrees, 2 on bad input."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.errors import SpecFormatError
from arm_kinematics_gate.model.spec_file import read_spec_file
from tests.arms import CX4_EE, CX4_PINNED, OTHER_ARMS
from tests.urdf_twins import FER_URDF, PANDA, PANDA_TWIN_FIELDS, UR5E_URDF, twin_spec

UR5E = OTHER_ARMS[0]
FEW = ["--samples", "20"]


def test_readers_exit_zero_when_every_reader_agrees(capsys: pytest.CaptureFixture[str]) -> None:
    """On the CX4 ikpy's and pinocchio's MJCF readers agree; the URDF readers say why not run."""
    assert main(["readers", str(CX4_PINNED), "--ee", CX4_EE, *FEW]) == 0
    out = capsys.readouterr().out
    assert "ikpy-mjcf" in out
    assert "every reader agrees with MuJoCo" in out
    assert "ikpy-urdf: not run (the arm names no URDF twin" in out


def test_readers_json_names_the_first_divergence_and_exits_one(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The UR5e twin with its base declared parts at the shoulder-lift axis (exit 1, JSON)."""
    args = ["readers", str(UR5E.mjcf), "--ee", UR5E.end_effector, "--urdf", str(UR5E_URDF)]
    args += ["--tip", "tool0", "--base", "0", "0", "0", "0", "0", str(math.pi), "--json", *FEW]
    assert main(args) == 1
    fields = json.loads(capsys.readouterr().out)
    assert fields["agree"] is False
    by_name = {r["reader"]: r for r in fields["readers"]}
    first = by_name["ikpy-urdf"]["differences"][0]
    assert first["where"] == "joint 'shoulder_lift_joint' (body 'upper_arm_link')"
    assert first["quantity"] == "axis position"


def test_readers_take_the_twin_from_the_spec_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`kinematics readers SPEC` takes the twin from the spec; the matching Panda twin agrees."""
    spec = twin_spec(tmp_path / "panda.kinematics.toml", PANDA_TWIN_FIELDS)
    twin = read_spec_file(spec).urdf
    assert twin is not None
    assert twin.urdf_joint("joint3") == "fer_joint3"
    # ikpy's MJCF reader misreads the Panda (test_readers.py), so the command exits 1.
    assert main(["readers", str(spec), "--json", *FEW]) == 1
    verdicts = {
        r["reader"]: r.get("agrees") for r in json.loads(capsys.readouterr().out)["readers"]
    }
    assert verdicts["ikpy-mjcf"] is False
    assert verdicts["ikpy-urdf"] is True


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ('urdf = "x.urdf"\n', "needs urdf and urdf_tip"),
        ('urdf = "x.urdf"\nurdf_tip = "t"\nurdf_base = [0, 0, 0]\n', "six finite numbers"),
        ('urdf = "x.urdf"\nurdf_tip = "t"\nurdf_joints = { a = 1 }\n', "urdf_joints"),
        ('urdf_tipp = "t"\n', r"unknown field\(s\) 'urdf_tipp'"),
        (
            'urdf = "x.urdf"\nurdf_tip = "t"\nurdf_tolerance = [1e-5]\n',
            "urdf_tolerance: expected two",
        ),
        ('urdf = "x.urdf"\nurdf_tip = "t"\nurdf_tolerance = [0, 1e-5]\n', "two positive numbers"),
    ],
)
def test_a_malformed_twin_field_is_refused_naming_it(
    tmp_path: Path, extra: str, message: str
) -> None:
    """A twin field that is missing its pair, of the wrong shape or misspelt is a spec error."""
    spec = twin_spec(tmp_path / "panda.kinematics.toml", extra)
    with pytest.raises(SpecFormatError, match=message):
        read_spec_file(spec)


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--urdf", "x.urdf"], "give both or neither"),
        (["--urdf", "missing.urdf", "--tip", "t"], "URDF 'missing.urdf': no such file"),
        (["--urdf", str(FER_URDF), "--tip", "nope"], "no link 'nope'; links: .*'fer_link7'"),
        (["--urdf", str(FER_URDF), "--tip", "fer_link7"], "declare urdf_joints"),
        (["--urdf", str(FER_URDF), "--tip", "fer_link7", "--joint", "joint1"], "MJCF_JOINT=URDF"),
        (["--urdf", str(FER_URDF), "--tip", "t", "--tolerance", "0", "1"], "both must be > 0"),
        (["--tolerance", "1e-5", "1e-5"], "goes with --urdf FILE --tip LINK"),
    ],
)
def test_readers_bad_input_is_one_line_and_exit_two(
    extra: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A missing URDF, an unknown tip link or unmatched joints: exit 2, one line naming them."""
    assert main(["readers", str(PANDA), "--ee", "link7", *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert re.search(message, err), err
