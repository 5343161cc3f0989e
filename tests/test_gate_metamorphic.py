"""The gate proves itself: generated equivalent rewrites pass it, generated kinematic edits fail it.

On the CX4 and every Menagerie arm, hypothesis generates (tests/gate_rewrites.py, all through
``mujoco.MjSpec``, saved by MuJoCo's own XML writer at full precision):

- equivalent rewrites, each kind alone and several combined (a quaternion negated or scaled;
  a rotation written as quat, axisangle, euler in any Euler sequence, xyaxes or zaxis; an axis
  scaled; every angle in degrees under angle="degree"; a zero <frame> around an element; an
  attribute moved into or out of a default class). The gate passes, the spec extracted from
  the rewritten file has the same canonical text, no compiled value moves by more than
  round-off (1e-12), ``kinematics spec --check`` exits 0, and the three FKs still agree with
  the original's to round-off;
- kinematic edits of at least 1e-6 m or rad (EDIT_THRESHOLD_M / _RAD in
  arm_kinematics_gate.model.diff, derived there from the gate's 1e-9 tolerance and MuJoCo's writer
  precision), made on top of a few random rewrites: the gate fails naming exactly the edited element
  and the quantity, and measures the edit's size; ``kinematics spec --check`` exits 1 printing it
  (on fewer cases: its report also computes the TCP effect).

Examples per arm: ci 11 rewrites and 12 edits (a few seconds of the default suite), thorough
600 rewrites and 600 edits (550 through the diff, 50 more through spec --check).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.profiles import budget
from arm_kinematics_gate.checks.strategies import joint_configs
from arm_kinematics_gate.checks.tolerances import assert_poses_agree
from arm_kinematics_gate.fk.hand import HandFK
from arm_kinematics_gate.fk.mujoco_fk import MujocoArm
from arm_kinematics_gate.model.diff import diff_specs, format_diff
from arm_kinematics_gate.model.extract import extract_spec
from arm_kinematics_gate.model.spec_file import spec_from_toml, spec_to_toml
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.readers.limits import EQUIVALENT, authored_spec
from tests.arms import CX4_EE, CX4_MJCF, GATE_ARMS
from tests.cli_runs import run_captured
from tests.gate_rewrites import (
    EDIT_KINDS,
    REWRITE_KINDS,
    Edit,
    GateArm,
    Step,
    edit,
    rewrite,
    rewrites,
)

# The gate measures an edit's size to the canonical rounding of the reviewed spec (at most
# 2e-12 for a rotation, less for the rest) plus round-off.
SIZE_SLACK = 1e-11
MJCF_NAME = "arm.xml"


@dataclass(frozen=True)
class Bench:
    """One arm under test: its unedited spec and FKs, and a folder to save rewrites in.

    Attributes:
        arm: the arm and its chain.
        base: its MjSpec, set to save at full precision (copied for each example).
        original: the unedited arm's FKs.
        reviewed: its reviewed spec, as read from its canonical text.
        text: that canonical text.
        spec_file: the reviewed spec file, naming ``folder / MJCF_NAME`` as its MJCF.
    """

    arm: GateArm
    base: mujoco.MjSpec
    original: Arm
    reviewed: KinematicSpec
    text: str
    spec_file: Path

    @property
    def mjcf(self) -> Path:
        """Where each example's MJCF is saved (the file the spec file names)."""
        return self.spec_file.parent / MJCF_NAME


@pytest.fixture(scope="session", params=GATE_ARMS, ids=[a[0] for a in GATE_ARMS])
def bench(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Bench:
    """Each arm, loaded once, with a folder of its own for the saved rewrites."""
    name, mjcf, end_effector = request.param
    original = Arm.load(mjcf, end_effector)
    folder = tmp_path_factory.mktemp(f"gate-{name.replace(':', '-')}")
    text = spec_to_toml(original.spec, mjcf=MJCF_NAME)
    spec_file = folder / "arm.kinematics.toml"
    spec_file.write_text(text, encoding="utf-8")
    return Bench(
        arm=GateArm(name, mjcf, end_effector, original.spec),
        base=authored_spec(mjcf),
        original=original,
        reviewed=spec_from_toml(text),
        text=text,
        spec_file=spec_file,
    )


def saved_model(bench: Bench, steps: list[Step]) -> mujoco.MjModel:
    """Apply the steps to a copy of the arm's MjSpec, save it as the MJCF, compile that file."""
    spec = bench.base.copy()
    for step in steps:
        step.apply(spec)
    bench.mjcf.write_text(spec.to_xml(), encoding="utf-8")
    return mujoco.MjModel.from_xml_path(str(bench.mjcf))


def spec_check(bench: Bench) -> tuple[int, str]:
    """Exit status and output of ``kinematics spec --check`` on the arm's spec file."""
    return run_captured(["spec", "--check", str(bench.spec_file)])


def assert_equivalent(bench: Bench, steps: list[Step], q: np.ndarray) -> None:
    """The gate passes, the spec text is the same, spec --check exits 0, the FKs agree."""
    model = saved_model(bench, steps)
    spec = extract_spec(model, bench.arm.end_effector)
    changes = diff_specs(bench.reviewed, spec)
    assert not changes, format_diff(changes)
    # Stronger than the gate: no compiled value moved by more than round-off (the most a
    # rewrite has moved one is 9.2e-16).
    moved = diff_specs(bench.original.spec, spec, EQUIVALENT)
    assert not moved, format_diff(moved)
    assert spec_to_toml(spec, mjcf=MJCF_NAME) == bench.text
    status, out = spec_check(bench)
    assert status == 0, out
    # The spec file's FKs (hand, ikpy) are the original's: its text is the same. MuJoCo's
    # FK on the rewritten model and the hand FK of its unrounded spec are new; both must
    # still agree with the original three to round-off.
    mujoco_pose = MujocoArm(model, spec).forward(q)
    assert_poses_agree(
        mujoco_pose, bench.original.mujoco.forward(q), "MuJoCo, rewritten vs original"
    )
    assert_poses_agree(HandFK(spec).forward(q), mujoco_pose, "hand FK vs MuJoCo, rewritten")
    assert_poses_agree(bench.original.ikpy.forward(q), mujoco_pose, "ikpy vs MuJoCo, rewritten")


@pytest.mark.parametrize("kind", REWRITE_KINDS)
@settings(max_examples=budget(dev=1, ci=1, thorough=25))
@given(data=st.data())
def test_each_equivalent_rewrite_alone_passes_the_gate(
    bench: Bench, kind: str, data: st.DataObject
) -> None:
    """One rewrite of each kind: no change, the same spec text, spec --check 0, FKs agree."""
    step = data.draw(rewrite(bench.arm, kind), label="rewrite")
    assert_equivalent(bench, [step], data.draw(joint_configs(bench.arm.reference), label="q"))


@settings(max_examples=budget(dev=2, ci=3, thorough=400))
@given(data=st.data())
def test_combined_equivalent_rewrites_pass_the_gate(bench: Bench, data: st.DataObject) -> None:
    """Up to five rewrites of any kinds in a row: still no change, the same text, FKs agree."""
    steps = data.draw(rewrites(bench.arm), label="rewrites")
    event(f"{len(steps)} rewrites")
    assert_equivalent(bench, steps, data.draw(joint_configs(bench.arm.reference), label="q"))


def assert_caught(bench: Bench, steps: list[Step], change: Edit) -> None:
    """The gate's diff names the edited element alone and the quantity, and measures it."""
    spec = extract_spec(saved_model(bench, steps), bench.arm.end_effector)
    changes = diff_specs(bench.reviewed, spec)
    message = format_diff(changes)
    assert changes, "edit missed"
    assert {c.where for c in changes} == {change.where}, message
    named = [c for c in changes if c.quantity.split()[0] == change.quantity]
    assert named, message
    assert f"{change.where} {change.quantity}" in message
    if change.size is not None:
        measured = named[0].size
        assert measured is not None
        assert abs(measured - change.size) <= SIZE_SLACK, message


@pytest.mark.parametrize("kind", EDIT_KINDS)
@settings(max_examples=budget(dev=1, ci=1, thorough=55))
@given(data=st.data())
def test_each_kinematic_edit_fails_the_gate_naming_it(
    bench: Bench, kind: str, data: st.DataObject
) -> None:
    """An edit of >= 1e-6 m or rad, under up to 3 rewrites: named and measured by the gate."""
    steps = data.draw(rewrites(bench.arm, min_size=0, max_size=3), label="rewrites")
    change = data.draw(edit(bench.arm, kind), label="edit")
    assert_caught(bench, [*steps, change.change], change)


# The report spec --check prints also measures the edit's effect on the TCP (an optimisation
# over the joint ranges, ~60 ms): fewer cases than the diff above, every kind drawn.
@settings(max_examples=budget(dev=1, ci=2, thorough=50))
@given(data=st.data())
def test_spec_check_exits_1_on_a_kinematic_edit_printing_it(
    bench: Bench, data: st.DataObject
) -> None:
    """Any kind of edit, under up to 3 rewrites: spec --check exits 1 naming it in its report."""
    steps = data.draw(rewrites(bench.arm, min_size=0, max_size=3), label="rewrites")
    kind = data.draw(st.sampled_from(EDIT_KINDS), label="kind")
    change = data.draw(edit(bench.arm, kind), label="edit")
    saved_model(bench, [*steps, change.change])
    status, out = spec_check(bench)
    assert status == 1, out
    assert f"{change.where} {change.quantity}" in out, out
    assert "TCP effect:" in out, out


def test_saving_the_unedited_model_keeps_its_kinematics_bit_for_bit(bench: Bench) -> None:
    """MuJoCo's writer with savecompiled="false" loses nothing: the premise of every case."""
    spec = extract_spec(saved_model(bench, []), bench.arm.end_effector)
    assert spec == bench.original.spec


def test_mujocos_default_writer_keeps_six_digits_which_the_gate_sees() -> None:
    """Saved the default way, the CX4's j1 range moves 3e-6 rad: why the edits start at 1e-6."""
    spec = mujoco.MjSpec.from_file(str(CX4_MJCF))
    model = mujoco.MjModel.from_xml_string(spec.to_xml())
    reviewed = Arm.load(CX4_MJCF, CX4_EE).spec
    changes = diff_specs(reviewed, extract_spec(model, CX4_EE))
    assert "joint 'j1' (body 'link1') range" in format_diff(changes)
    j1 = next(c for c in changes if c.where.startswith("joint 'j1'"))
    assert j1.size is not None
    assert 1e-6 < j1.size < 5e-6
