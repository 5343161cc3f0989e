"""Independent readers against MuJoCo: measured facts about the CX4, Menagerie arms and twins.

Every expected outcome here is a property of the files themselves (their digits, default
classes, base frames), found by reading them, never a tolerance chosen to pass.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.model.twin import UrdfTwin
from arm_kinematics_gate.readers.chain import ReaderName, Reading, xyz_rpy
from arm_kinematics_gate.readers.compare import compare
from arm_kinematics_gate.readers.ikpy_mjcf import IkpyMjcfReading
from arm_kinematics_gate.readers.measure import Quantity, ReaderReport
from arm_kinematics_gate.readers.pinocchio_reader import (
    MISSING,
    PinocchioReading,
    pinocchio_available,
)
from arm_kinematics_gate.readers.reference import MujocoReference
from arm_kinematics_gate.readers.run import NotRun, reading
from arm_kinematics_gate.readers.text import describe_transform
from arm_kinematics_gate.transforms import rotation_angle
from tests.arms import CX4_EE, CX4_PINNED, JACO, OTHER_ARMS
from tests.nested_runs import run_shipped_check
from tests.urdf_twins import (
    PANDA,
    PANDA_TWIN_FIELDS,
    UR5E_BASE,
    UR5E_URDF,
    edited_urdf,
    panda_twin,
    set_child,
    twin_spec,
)

needs_pinocchio = pytest.mark.skipif(not pinocchio_available(), reason=MISSING)
SAMPLES = 60
UR5E = OTHER_ARMS[0]
# Menagerie writes 2 pi as 6.28319 and the UR5e elbow's pi as 3.1415.
TWO_PI_DIGITS = abs(2 * math.pi - 6.28319)
PI_DIGITS = abs(math.pi - 3.1415)


def measured(reader: Reading, arm: Arm, samples: int = SAMPLES) -> ReaderReport:
    """The reader compared with MuJoCo on a fixed uniform sample of the ranges."""
    q = uniform_configs(arm.spec, np.random.default_rng(1), samples)
    return compare(reader, MujocoReference(arm), q)


def _line(note: str | None, element: str) -> str:
    """The line of a limitation note about one element."""
    assert note is not None
    (line,) = [line for line in note.splitlines() if line.strip().startswith(f"- {element}:")]
    return line


def turn_about_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


ARMS = [(CX4_PINNED, CX4_EE), *((a.mjcf, a.end_effector) for a in OTHER_ARMS)]
ARM_IDS = ["cx4", *(a.id for a in OTHER_ARMS)]


@pytest.fixture(scope="module", params=ARMS, ids=ARM_IDS)
def any_arm(request: pytest.FixtureRequest) -> Arm:
    """The CX4 and each Menagerie arm."""
    mjcf, ee = request.param
    return Arm.load(mjcf, ee)


def test_ikpy_mjcf_reader_matches_mujoco_poses_where_joints_name_their_class(
    any_arm: Arm,
) -> None:
    """ikpy's MJCF reader agrees on the CX4, UR5e, vx300s; Panda and Lite 6 part at joint1."""
    # Their joints take axis 0 0 1 from a childclass set on the root body, which ikpy skips.
    report = measured(IkpyMjcfReading(any_arm), any_arm)
    stem = any_arm.mjcf.stem
    if stem.startswith(("panda", "lite6")):
        first = report.first
        assert first is not None
        assert (first.where, first.quantity) == (
            "joint 'joint1' (body 'link1')",
            Quantity.AXIS_DIRECTION,
        )
        assert first.size == pytest.approx(math.pi / 2, abs=1e-12)
        assert report.note is not None
        cls = "panda" if stem.startswith("panda") else "lite6"
        assert f"(class {cls!r}), ikpy [0, 1, 0]" in _line(report.note, "joint 'joint1'")
        assert "agrees with MuJoCo" in report.note  # the rewrite that ikpy reads proves it
    else:
        assert report.differences == (), report.text()
        assert report.worst_position <= 1e-12


def test_ikpy_mjcf_reader_drops_ranges_inherited_from_a_parent_default_class() -> None:
    """On the UR5e ikpy reads the five joints whose range comes from class ur5e as unlimited."""
    arm = Arm.load(UR5E.mjcf, UR5E.end_effector)
    report = measured(IkpyMjcfReading(arm), arm)
    unlimited = [d.where for d in report.ranges if d.reader == "unlimited"]
    assert unlimited == [
        f"joint {name!r}"
        for name in (
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint",
        )
    ]
    assert report.note is not None
    assert "class 'size1'), ikpy unlimited" in _line(report.note, "joint 'wrist_1_joint'")


def test_a_rule_many_elements_break_is_stated_once_then_each_element_listed() -> None:
    """JACO's six joints take their axis from classes ikpy skips: the rule once, six lines."""
    arm = Arm.load(JACO.mjcf, JACO.end_effector)
    note = measured(IkpyMjcfReading(arm), arm).note
    assert note is not None
    assert note.count("MJCF gives a joint what it does not write") == 1
    assert note.count("its fallback when neither the joint") == 1
    for k in range(1, 7):
        assert "ikpy [0, 1, 0]" in _line(note, f"joint 'joint_{k}'")
    assert "joint 'joint_5', joint 'joint_6' each written with its own axis" in note


@needs_pinocchio
def test_pinocchio_mjcf_reader_matches_mujoco_except_a_turned_root_body(any_arm: Arm) -> None:
    """pinocchio agrees on every arm but the UR5e, whose root body's turn of pi it drops."""
    report = measured(PinocchioReading.from_mjcf(any_arm), any_arm)
    if any_arm.mjcf.stem != "ur5e_kinematic":
        assert report.agrees, report.text()
        return
    first, fit = report.first, report.fit
    assert first is not None
    assert fit is not None
    assert (first.where, first.quantity) == ("body 'base'", Quantity.ROTATION)
    assert first.size == pytest.approx(math.pi, abs=1e-12)
    assert fit.fits
    assert rotation_angle(fit.base[:3, :3], turn_about_z(math.pi)) <= 1e-12
    assert report.note is not None
    assert "dropping its pos and quat" in report.note


@needs_pinocchio
def test_pinocchio_drops_the_offset_of_a_jointless_root_body(tmp_path: Path) -> None:
    """A root body 0.12 m up is read at the origin: the base translation is named and fitted."""
    mjcf = tmp_path / "raised.xml"
    mjcf.write_text(
        '<mujoco><worldbody><body name="base" pos="0 0 0.12">'
        '<body name="link1" pos="0 0 0.1"><joint name="j1" axis="0 0 1" range="-3 3"/>'
        '<geom size="0.01"/>'
        '<body name="link2" pos="0.2 0 0"><joint name="j2" axis="0 1 0" range="-2 2"/>'
        '<geom size="0.01"/>'
        '<site name="tcp" pos="0.1 0 0"/></body></body></body></worldbody></mujoco>',
        encoding="utf-8",
    )
    arm = Arm.load(mjcf, "tcp")
    report = measured(PinocchioReading.from_mjcf(arm), arm)
    first, fit = report.first, report.fit
    assert first is not None
    assert fit is not None
    assert (first.where, first.quantity) == ("body 'base'", Quantity.TRANSLATION)
    assert first.size == pytest.approx(0.12, abs=1e-12)
    assert fit.fits
    np.testing.assert_allclose(fit.base[:3, 3], [0, 0, 0.12], atol=1e-12)
    assert report.note is not None


URDF_READERS = [
    ReaderName.IKPY_URDF,
    pytest.param(ReaderName.PINOCCHIO_URDF, marks=needs_pinocchio),
]


def twin_report(name: ReaderName, mjcf: Path, ee: str, twin: UrdfTwin) -> ReaderReport:
    arm = Arm.load(mjcf, ee)
    built = reading(name, arm, twin)
    assert not isinstance(built, NotRun), built
    return measured(built, arm)


@pytest.mark.parametrize("name", URDF_READERS, ids=str)
def test_ur5e_urdf_is_turned_pi_about_z_from_the_menagerie_world(name: ReaderName) -> None:
    """Undeclared, the best base is a turn of pi about z (Menagerie #75); it leaves mm apart."""
    report = twin_report(name, UR5E.mjcf, UR5E.end_effector, UrdfTwin(UR5E_URDF, "tool0"))
    fit = report.fit
    assert fit is not None
    assert rotation_angle(fit.base[:3, :3], turn_about_z(math.pi)) <= 1e-9
    assert not fit.fits


@pytest.mark.parametrize("name", URDF_READERS, ids=str)
def test_ur5e_urdf_with_its_base_declared_parts_at_the_shoulder_height(name: ReaderName) -> None:
    """With the base declared the twins part at the shoulder height, 0.163 m against 0.1625 m."""
    # The ranges differ by Menagerie's 6-digit 2 pi (6.28319) and the elbow's 3.1415.
    twin = UrdfTwin(UR5E_URDF, "tool0", base=UR5E_BASE)
    report = twin_report(name, UR5E.mjcf, UR5E.end_effector, twin)
    first = report.first
    assert first is not None
    assert (first.where, first.quantity) == (
        "joint 'shoulder_lift_joint' (body 'upper_arm_link')",
        Quantity.AXIS_POSITION,
    )
    assert first.size == pytest.approx(0.163 - 0.1625, abs=1e-9)
    sizes = {d.where: d.size for d in report.ranges}
    assert sizes.pop("joint 'elbow_joint'") == pytest.approx(PI_DIGITS, abs=1e-12)
    assert sizes == pytest.approx(dict.fromkeys(sizes, TWO_PI_DIGITS), abs=1e-12)
    assert len(sizes) == 5


@pytest.mark.parametrize("name", URDF_READERS, ids=str)
def test_panda_urdf_matches_the_mjcf_to_round_off(name: ReaderName) -> None:
    """franka_description's Panda to fer_link7 is Menagerie's to link7: poses and ranges."""
    report = twin_report(name, PANDA, "link7", panda_twin())
    assert report.agrees, report.text()
    assert report.worst_position <= 1e-14


@pytest.mark.parametrize("name", URDF_READERS, ids=str)
def test_panda_attachment_differs_by_its_seven_digit_quaternion(name: ReaderName) -> None:
    """The attachment differs from fer_link8 turned 3 pi / 4 by its 7-digit quaternion only."""
    # Menagerie writes it 0.3826834 0 0 0.9238795; a constant tool turn fits.
    twin = panda_twin(tip="fer_link8", tool=(0.0, 0.0, 0.0, 0.0, 0.0, -3 * math.pi / 4))
    report = twin_report(name, PANDA, "attachment_site", twin)
    written = 2 * math.atan2(0.9238795, 0.3826834)
    first, fit = report.first, report.fit
    assert first is not None
    assert fit is not None
    assert (first.where, first.quantity) == ("tip", Quantity.ROTATION)
    assert first.size == pytest.approx(abs(written - 3 * math.pi / 4), rel=1e-6)
    assert report.worst_position <= 1e-14
    assert fit.fits


FAULTS = {
    "axis sign": ("fer_joint4", set_child("axis", "xyz", "0 0 -1")),
    "0.1 mm origin": ("fer_joint3", set_child("origin", "xyz", "0.0001 -0.316 0")),
    "range": ("fer_joint6", set_child("limit", "upper", "3.7")),
    "base yaw": ("fer_base_joint", set_child("origin", "rpy", "0 0 0.01")),
}


@pytest.mark.parametrize("name", URDF_READERS, ids=str)
@pytest.mark.parametrize("fault", list(FAULTS))
def test_a_fault_injected_into_the_urdf_twin_is_caught_and_named(
    fault: str, name: ReaderName, tmp_path: Path
) -> None:
    """An axis sign, a 0.1 mm origin, a range and a base yaw are each found and named."""
    joint, edit = FAULTS[fault]
    twin = panda_twin(urdf=edited_urdf(tmp_path / "fer.urdf", joint, edit))
    report = twin_report(name, PANDA, "link7", twin)
    assert not report.agrees
    assert report.note is None  # a twin's difference is the files', never excused as a gap
    first = report.first
    if fault == "axis sign":
        assert first is not None
        assert (first.where, first.quantity) == (
            "joint 'joint4' (body 'link4')",
            Quantity.AXIS_SIGN,
        )
    elif fault == "0.1 mm origin":
        assert first is not None
        assert (first.where, first.quantity) == (
            "joint 'joint3' (body 'link3')",
            Quantity.AXIS_POSITION,
        )
        assert first.size == pytest.approx(1e-4, abs=1e-12)
    elif fault == "range":
        assert report.differences == ()
        assert [(d.where, d.size) for d in report.ranges] == [
            ("joint 'joint6'", pytest.approx(0.0525, abs=1e-12))
        ]
    else:
        fit = report.fit
        assert fit is not None
        assert fit.fits
        # The base to declare so that the twin matches: the injected yaw undone.
        assert xyz_rpy(fit.base)[5] == pytest.approx(-0.01, abs=1e-12)


def test_the_shipped_checks_read_the_twin_a_spec_names(
    tmp_path: Path, nested_pytester: pytest.Pytester
) -> None:
    """`pytest --spec` on a spec naming the Panda's twin runs and passes both URDF readers."""
    spec = twin_spec(tmp_path / "panda.kinematics.toml", PANDA_TWIN_FIELDS)
    result = run_shipped_check(
        nested_pytester, "test_readers.py", "--spec", str(spec), "-k", "urdf"
    )
    outcomes = result.parseoutcomes()
    ran = 4 if pinocchio_available() else 2
    assert outcomes.get("passed") == ran, result.stdout.str()


def test_a_sheared_frame_is_described_as_no_rotation_not_given_angles() -> None:
    """A matrix with det > 0 that is no rotation (a misread, non-unit axis) gets no rpy."""
    axis = np.array([0.0, 1.1, 0.0])  # Rodrigues' formula with a non-unit axis: a shear
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    pose = np.eye(4)
    pose[:3, :3] = np.eye(3) + math.sin(1.0) * k + (1 - math.cos(1.0)) * k @ k
    assert np.linalg.det(pose[:3, :3]) > 0
    text = describe_transform(pose)
    assert "no rotation (det" in text
    assert "rpy" not in text
