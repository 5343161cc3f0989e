"""The independent readers on equivalent rewrites of the arms: agreement, or a proven limitation.

Hypothesis draws the gate's equivalent rewrites (tests/gate_rewrites.py: a quaternion negated
or scaled, a rotation as quat/axisangle/euler/xyaxes/zaxis, any eulerseq, an axis scaled,
degrees, a zero <frame>, attributes into or out of default classes) on the CX4 and every
Menagerie arm, saved by MuJoCo's own writer. ikpy's and pinocchio's MJCF readers must then
never error, and each either agrees with MuJoCo or misreads the file only by its known
limitations (arm_kinematics_gate.readers.limits), each proven by the rewrite it reads right; and the
limitations named are the ones the drawn rewrite can cause, beyond those of the unedited file
as MuJoCo writes it (measured, per reader and per kind, in EXPECTED).

Examples: ci one per rewrite kind on the CX4 and one combined list per other arm (a few
seconds); thorough 25 per kind and 100 combined lists per arm.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.profiles import budget
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.readers.chain import ReaderName
from arm_kinematics_gate.readers.compare import compare
from arm_kinematics_gate.readers.ikpy_mjcf import explain_ikpy
from arm_kinematics_gate.readers.limits import Explanation, Fix, authored_spec
from arm_kinematics_gate.readers.pinocchio_reader import (
    MISSING,
    PinocchioReading,
    explain_pinocchio,
    pinocchio_available,
)
from arm_kinematics_gate.readers.reference import MujocoReference
from arm_kinematics_gate.readers.run import NotRun, Unreadable, reading
from tests.arms import ARX_L5, CX4_EE, CX4_PINNED, GATE_ARMS
from tests.gate_rewrites import (
    REWRITE_KINDS,
    FormDraws,
    GateArm,
    Step,
    out_of_default,
    rewrite,
    rewrite_rotation,
    scale_axis,
    toggle_degrees,
    wrap_in_frame,
)
from tests.nested_runs import run_shipped_check

READERS = [
    ReaderName.IKPY_MJCF,
    *([ReaderName.PINOCCHIO_MJCF] if pinocchio_available() else []),
]
SAMPLES = 16
# What each rewrite kind makes a reader misread, beyond what it misreads in the unedited file
# as MuJoCo's writer saves it (measured on the seven arms):
# - ikpy: an upper-case eulerseq letter (QUAT), an axis of another length (UNIT_AXIS), a
#   range in degrees or an attribute from a class it does not look in (EXPLICIT_JOINT), a
#   body in a <frame> (UNFRAME), a rotation it stores as roll-pitch-yaw near gimbal lock
#   (AS_READ: a rewritten rotation can land within 1.5e-5 rad of it), a zaxis it converts
#   by arccos or snaps to +-z (QUAT: the ARX L5's link3, 7.3e-6 rad short of a half turn);
# - pinocchio: an axisangle axis of another length (UNIT_AXISANGLE), an upper-case eulerseq
#   letter or a zaxis near -z (QUAT), any element in a <frame> (UNFRAME), a class ref
#   (CLASS_REF).
EXPECTED: dict[ReaderName, dict[str, frozenset[Fix]]] = {
    ReaderName.IKPY_MJCF: {
        "quaternion negation": frozenset({Fix.AS_READ}),
        "rotation form": frozenset({Fix.QUAT, Fix.AS_READ}),
        "euler sequence": frozenset({Fix.QUAT, Fix.AS_READ}),
        "axis scaling": frozenset({Fix.UNIT_AXIS}),
        "degrees": frozenset({Fix.EXPLICIT_JOINT}),
        "zero frame": frozenset({Fix.UNFRAME}),
        "into default": frozenset({Fix.EXPLICIT_JOINT}),
        "out of default": frozenset({Fix.EXPLICIT_JOINT}),
    },
    ReaderName.PINOCCHIO_MJCF: {
        "quaternion negation": frozenset(),
        "rotation form": frozenset({Fix.UNIT_AXISANGLE, Fix.QUAT}),
        "euler sequence": frozenset({Fix.QUAT}),
        "axis scaling": frozenset(),
        "degrees": frozenset(),
        "zero frame": frozenset({Fix.UNFRAME}),
        "into default": frozenset(),
        "out of default": frozenset({Fix.CLASS_REF}),
    },
}


@dataclass(frozen=True)
class Outcome:
    """One reader on one file: None agrees; else the explanation (fixes it needed)."""

    explanation: Explanation | None

    @property
    def fixes(self) -> frozenset[Fix]:
        """The rewrites its proof needed."""
        return frozenset() if self.explanation is None else self.explanation.fixes


def outcome(name: ReaderName, arm: Arm) -> Outcome:
    """What the reader makes of the arm's file: agreement, or its proven limitations.

    Fails the test on an unexplained disagreement; an error propagates (never expected).
    """
    q = uniform_configs(arm.spec, np.random.default_rng(3), SAMPLES)
    built = reading(name, arm, None)
    assert not isinstance(built, NotRun)  # only installed readers are drawn
    if isinstance(built, Unreadable):
        return Outcome(built.why)
    report = compare(built, MujocoReference(arm), q, explain=False)
    if report.agrees:
        return Outcome(None)
    if isinstance(built, PinocchioReading) and built.root_note(report) is not None:
        return Outcome(None)  # pinocchio's dropped root body pose: no rewrite removes it
    explain: Callable[[Arm, np.ndarray], Explanation | None] = (
        explain_ikpy if name is ReaderName.IKPY_MJCF else explain_pinocchio
    )
    why = explain(arm, q)
    assert why is not None, f"unexplained:\n{report.text()}"
    assert why.after.agrees or why.rest is not None, why.text()
    return Outcome(why)


@dataclass(frozen=True)
class Bench:
    """One arm: its gate arm, its MjSpec, and what each reader makes of it unedited."""

    arm: GateArm
    base: mujoco.MjSpec
    folder: Path
    unedited: dict[ReaderName, Outcome]

    def saved(self, steps: list[Step]) -> Arm:
        """The steps applied to a copy of the arm, saved by MuJoCo's writer and loaded."""
        spec = self.base.copy()
        for step in steps:
            step.apply(spec)
        path = self.folder / "arm.xml"
        path.write_text(spec.to_xml(), encoding="utf-8")
        return Arm.load(path, self.arm.end_effector)


# Each rewrite kind alone on the CX4 in every profile, on every arm in the thorough one.
KIND_ARMS = GATE_ARMS if budget(dev=0, ci=0, thorough=1) else GATE_ARMS[:1]


@pytest.fixture(scope="session")
def bench(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Bench:
    """An arm (parametrised indirectly), its unedited file as MuJoCo writes it, read by all."""
    name, mjcf, end_effector = request.param
    arm = GateArm(name, mjcf, end_effector, Arm.load(mjcf, end_effector).spec)
    folder = tmp_path_factory.mktemp(f"readers-{name.replace(':', '-')}")
    partial = Bench(arm, authored_spec(mjcf), folder, {})
    unedited = partial.saved([])
    return Bench(arm, partial.base, folder, {r: outcome(r, unedited) for r in READERS})


def assert_known(bench: Bench, kinds: set[str], arm: Arm) -> None:
    """Each reader agrees, or misreads only as the unedited file and the kinds allow."""
    for name in READERS:
        found = outcome(name, arm)
        allowed = bench.unedited[name].fixes.union(*(EXPECTED[name][k] for k in kinds))
        text = None if found.explanation is None else found.explanation.text()
        assert found.fixes <= allowed, (name, kinds, text)


@pytest.mark.parametrize("bench", KIND_ARMS, ids=[a[0] for a in KIND_ARMS], indirect=True)
@pytest.mark.parametrize("kind", REWRITE_KINDS)
@settings(max_examples=budget(dev=1, ci=1, thorough=25))
@given(data=st.data())
def test_each_rewrite_kind_is_read_or_misread_only_by_known_limitations(
    bench: Bench, kind: str, data: st.DataObject
) -> None:
    """One rewrite of a kind: every reader agrees, or its proven limitations are the kind's."""
    step = data.draw(rewrite(bench.arm, kind), label="rewrite")
    assert_known(bench, {kind}, bench.saved([step]))


@pytest.mark.parametrize("bench", GATE_ARMS, ids=[a[0] for a in GATE_ARMS], indirect=True)
@settings(max_examples=budget(dev=1, ci=1, thorough=100))
@given(data=st.data())
def test_combined_rewrites_are_read_or_misread_only_by_known_limitations(
    bench: Bench, data: st.DataObject
) -> None:
    """Up to five rewrites of any kinds: agreement, or the kinds' proven limitations only."""
    kinds = data.draw(st.lists(st.sampled_from(REWRITE_KINDS), min_size=1, max_size=5))
    steps = [data.draw(rewrite(bench.arm, kind), label=kind) for kind in kinds]
    assert_known(bench, set(kinds), bench.saved(steps))


def test_mujocos_writing_of_the_unedited_cx4_is_misread_by_ikpy_at_j1_only(
    tmp_path: Path,
) -> None:
    """MuJoCo's writer leaves out j1's axis (0 0 1, its default): ikpy reads 0 1 0 there only."""
    mjcf = tmp_path / "cx4.xml"
    mjcf.write_text(authored_spec(CX4_PINNED).to_xml(), encoding="utf-8")
    arm = Arm.load(mjcf, CX4_EE)
    why = outcome(ReaderName.IKPY_MJCF, arm).explanation
    assert why is not None
    (only,) = why.limitations
    assert (only.element, only.fix) == ("joint 'j1'", Fix.EXPLICIT_JOINT)
    assert "axis: MuJoCo [0, 0, 1] (class 'cx4'), ikpy [0, 1, 0]" in only.reads
    assert why.after.agrees
    assert why.after.worst_position <= 1e-12
    if pinocchio_available():
        assert outcome(ReaderName.PINOCCHIO_MJCF, arm).explanation is None


def saved_with(tmp_path: Path, mjcf: Path, end_effector: str, steps: list[Step]) -> Arm:
    """The arm's file with the steps applied, as MuJoCo's writer saves it, loaded."""
    spec = authored_spec(mjcf)
    for step in steps:
        step.apply(spec)
    path = tmp_path / "arm.xml"
    path.write_text(spec.to_xml(), encoding="utf-8")
    return Arm.load(path, end_effector)


def test_a_zaxis_7e_6_rad_short_of_a_half_turn_is_a_proven_misread_of_both_readers(
    tmp_path: Path,
) -> None:
    """The ARX L5's link3 written as a zaxis: ikpy snaps it to 180 degrees, pinocchio loses it.

    Its turn is pi - 7.3e-6 rad about x: the zaxis (0, -7.3e-6, -1) has 1 + cos = 2.7e-11,
    within ikpy's 1e-10 snap to exactly 180 degrees and where pinocchio's conversion is no
    rotation to 1e-12. Written as a quaternion, both read it right.
    """
    arm = saved_with(
        tmp_path,
        ARX_L5.mjcf,
        ARX_L5.end_effector,
        [rewrite_rotation("body", "link3", False, "zaxis", FormDraws(1.0, False, 0, 0.0))],
    )
    readers = [ReaderName.IKPY_MJCF, *([ReaderName.PINOCCHIO_MJCF] * pinocchio_available())]
    for name in readers:
        why = outcome(name, arm).explanation
        assert why is not None, name
        link3 = [f for f in why.limitations if f.element == "body 'link3'"]
        assert [f.fix for f in link3] == [Fix.QUAT], why.text()
        assert why.after.agrees, why.text()


def test_three_nested_frames_are_unframed_one_round_each(tmp_path: Path) -> None:
    """Lite 6, joint3's axis 10 long, link1-3 each in a <frame> in the last: ikpy, explained.

    ikpy stops at the first framed body, so each round of the proof reaches one more body and
    then its joint: five rounds here (the proof used to stop after four).
    """
    case = GATE_ARMS[5]
    arm = saved_with(
        tmp_path,
        case[1],
        case[2],
        [
            scale_axis("joint3", 10.0),
            *(wrap_in_frame("body", body) for body in ("link1", "link2", "link3")),
        ],
    )
    why = outcome(ReaderName.IKPY_MJCF, arm).explanation
    assert why is not None
    unframed = {f.element for f in why.limitations if f.fix is Fix.UNFRAME}
    assert unframed == {"body 'link1'", "body 'link2'", "body 'link3'"}, why.text()
    assert why.after.agrees


@pytest.mark.skipif(not pinocchio_available(), reason=MISSING)
def test_an_axisangle_axis_3e_13_off_unit_length_is_a_proven_pinocchio_misread(
    tmp_path: Path,
) -> None:
    """Panda link2 as an axisangle whose axis is 1 + 3.4e-13 long: 1.2e-12 rad off, explained."""
    case = GATE_ARMS[3]
    draws = FormDraws(1.0000000000003393, False, 0, 0.0)
    arm = saved_with(
        tmp_path, case[1], case[2], [rewrite_rotation("body", "link2", False, "axisangle", draws)]
    )
    why = outcome(ReaderName.PINOCCHIO_MJCF, arm).explanation
    assert why is not None
    assert {(f.element, f.fix) for f in why.limitations} == {("body 'link2'", Fix.UNIT_AXISANGLE)}


@pytest.mark.skipif(not pinocchio_available(), reason=MISSING)
def test_pinocchio_converts_a_class_ref_by_the_class_s_joint_type(tmp_path: Path) -> None:
    """UR5e in degrees, class size3 with ref 0.25 and type slide: ranges shifted by 0.25 rad.

    The joints write their own type (hinge) and ref (0); pinocchio subtracts the class's ref
    from the range, converted from degrees by the class's type (slide: not at all).
    """
    ur5e = GATE_ARMS[1]
    arm = saved_with(
        tmp_path,
        ur5e[1],
        ur5e[2],
        [
            toggle_degrees(),
            out_of_default("shoulder_pan_joint", "ref"),
            out_of_default("shoulder_pan_joint", "type"),
        ],
    )
    why = outcome(ReaderName.PINOCCHIO_MJCF, arm).explanation
    assert why is not None
    (only,) = why.limitations
    assert (only.element, only.fix) == ("class 'size3'", Fix.CLASS_REF)
    assert "ref 0.25 (not converted from degrees: the class's joint type is slide)" in only.reads


@pytest.mark.skipif(not pinocchio_available(), reason=MISSING)
def test_the_shipped_check_xfails_a_body_in_a_zero_frame_naming_it(
    tmp_path: Path, nested_pytester: pytest.Pytester
) -> None:
    """CX4 with link3 in a zero <frame>: both MJCF readers xfail naming body 'link3', no error."""
    spec = authored_spec(CX4_PINNED)
    wrap_in_frame("body", "link3").apply(spec)
    mjcf = tmp_path / "cx4_framed.xml"
    mjcf.write_text(spec.to_xml(), encoding="utf-8")
    result = run_shipped_check(
        nested_pytester, "test_readers.py", "-rx", "--mjcf", str(mjcf), "--ee", CX4_EE, "-k", "mjcf"
    )
    outcomes = result.parseoutcomes()
    text = result.stdout.str()
    assert outcomes.get("xfailed") == 4, text
    assert not {"errors", "error", "failed"} & set(outcomes), text
    assert "body 'link3': MJCF places a <frame>'s children in the enclosing body" in text
    assert "no link for joint(s) ['j3', 'j4', 'j5', 'j6']" in text
    assert "pinocchio's model has no body 'link3'" in text
