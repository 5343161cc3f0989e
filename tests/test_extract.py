"""The extractor reads MuJoCo's compiled model and survives the traps of real MJCF files."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from arm_kinematics_gate.errors import (
    AmbiguousEndEffectorError,
    UnknownEndEffectorError,
    UnsupportedChainError,
)
from arm_kinematics_gate.fk.hand import HandFK
from arm_kinematics_gate.fk.mujoco_fk import MujocoArm
from arm_kinematics_gate.model.extract import extract_spec, model_name
from arm_kinematics_gate.model.types import FrameKind, JointType
from arm_kinematics_gate.transforms import quat_angle


def compile_mjcf(body: str, *, head: str = '<compiler angle="radian"/>') -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(
        f'<mujoco model="tiny">{head}<worldbody>{body}</worldbody></mujoco>'
    )


def test_axes_and_ranges_come_from_default_classes() -> None:
    """Axis and range set only by a (nested) default class reach the spec; overrides win."""
    model = compile_mjcf(
        """<body name="a" childclass="arm"><joint name="j1"/><geom size=".1"/>
             <body name="b" pos="0 0 1"><joint name="j2" class="wide" axis="1 0 0"/>
               <geom size=".1"/><site name="tip" pos="0 0 1"/></body></body>""",
        head="""<compiler angle="radian"/><default><default class="arm">
                  <joint axis="0 1 0" range="-1 1"/>
                  <default class="wide"><joint range="-2 2"/></default></default></default>""",
    )
    j1, j2 = extract_spec(model, "tip").joints
    assert (j1.axis, j1.range) == ((0.0, 1.0, 0.0), (-1.0, 1.0))
    assert (j2.axis, j2.range) == ((1.0, 0.0, 0.0), (-2.0, 2.0))


def test_unnormalised_quaternions_and_euler_degrees_are_resolved_by_mujoco() -> None:
    """quat="1 1 0 0" and euler in degrees become unit quaternions of the intended rotation."""
    model = compile_mjcf(
        """<body name="a" quat="1 1 0 0"><joint name="j1"/><geom size=".1"/>
             <body name="b" euler="0 0 90"><joint name="j2"/><geom size=".1"/>
               <site name="tip" axisangle="0 1 0 180"/></body></body>""",
        head='<compiler angle="degree"/>',
    )
    a, b, tip = extract_spec(model, "tip").frames
    h = math.sqrt(0.5)
    # Rotations compared as rotations (by angle): q and -q are the same frame.
    assert quat_angle(a.rotation, (h, h, 0, 0)) <= 1e-15
    assert quat_angle(b.rotation, (h, 0, 0, h)) <= 1e-15
    assert quat_angle(tip.rotation, (0, 0, 1, 0)) <= 1e-15


def test_joint_ranges_written_in_degrees_are_radians_in_the_spec() -> None:
    """With angle="degree" a hinge range of +-90 reaches the spec as +-pi/2 rad."""
    model = compile_mjcf(
        '<body name="a"><joint name="j1" range="-90 90"/><geom size=".1"/></body>',
        head='<compiler angle="degree"/>',
    )
    (joint,) = extract_spec(model, "a").joints
    np.testing.assert_allclose(joint.range, (-math.pi / 2, math.pi / 2), rtol=1e-15)


def test_jointless_bodies_stay_as_fixed_frames_of_the_chain() -> None:
    """A jointless body between joints and after the last joint is kept as a fixed frame."""
    model = compile_mjcf(
        """<body name="base" pos="0 0 0.1"><geom size=".1"/>
             <body name="l1"><joint name="j1" axis="0 0 1"/><geom size=".1"/>
               <body name="spacer" pos="0.2 0 0" quat="0 0 0 1"><geom size=".1"/>
                 <body name="l2" pos="0.3 0 0"><joint name="j2" axis="0 1 0"/><geom size=".1"/>
                   <body name="tool" pos="0 0 0.05"><geom size=".1"/></body>
                 </body></body></body></body>"""
    )
    spec = extract_spec(model, "tool")
    assert [(f.name, len(f.joints)) for f in spec.frames] == [
        ("base", 0),
        ("l1", 1),
        ("spacer", 0),
        ("l2", 1),
        ("tool", 0),
    ]
    assert spec.end_effector_kind is FrameKind.BODY


def test_branches_and_gripper_joints_off_the_chain_are_left_out() -> None:
    """Finger slides and sibling bodies are not on the path to the end effector."""
    model = compile_mjcf(
        """<body name="l1"><joint name="j1"/><geom size=".1"/>
             <body name="finger"><joint name="finger" type="slide" range="0 0.04"/>
               <geom size=".01"/></body>
             <body name="palm" pos="0 0 0.1"><geom size=".1"/><site name="tcp"/></body></body>"""
    )
    assert extract_spec(model, "tcp").joint_names == ("j1",)


def test_qpos_addresses_come_from_jnt_qposadr_not_joint_order() -> None:
    """A free object before the arm shifts qpos; the MuJoCo adapter still moves the arm."""
    model = compile_mjcf(
        """<body name="box" pos="1 1 1"><freejoint/><geom size=".05"/></body>
           <body name="l1"><joint name="j1" axis="0 0 1"/><geom size=".1"/>
             <site name="tcp" pos="0.5 0 0"/></body>"""
    )
    spec = extract_spec(model, "tcp")
    assert model.nq == 8
    pose = MujocoArm(model, spec).forward([math.pi / 2])
    np.testing.assert_allclose(pose[:3, 3], (0, 0.5, 0), atol=1e-15)
    np.testing.assert_allclose(HandFK(spec).forward([math.pi / 2])[:3, 3], (0, 0.5, 0), atol=1e-15)


def test_unlimited_joints_have_no_range() -> None:
    """A joint without limits is unlimited in the spec (and +-inf in lower/upper)."""
    model = compile_mjcf(
        '<body name="a"><joint name="j1" limited="false"/><geom size=".1"/></body>'
    )
    spec = extract_spec(model, "a")
    assert spec.joints[0].range is None
    assert (spec.lower[0], spec.upper[0]) == (-math.inf, math.inf)


def test_joint_anchor_reference_and_slide_type_are_recorded() -> None:
    """Off-centre hinge anchors, ``ref`` and slide joints reach the spec as written."""
    model = compile_mjcf(
        """<body name="a"><joint name="j1" pos="0.1 0 0" ref="0.3"/><geom size=".1"/>
             <body name="b"><joint name="s" type="slide" axis="0 0 2" range="0 1"/>
               <geom size=".1"/></body></body>"""
    )
    j1, s = extract_spec(model, "b").joints
    assert (j1.anchor, j1.reference, j1.type) == ((0.1, 0.0, 0.0), 0.3, JointType.HINGE)
    assert (s.type, s.axis) == (JointType.SLIDE, (0.0, 0.0, 1.0))


def test_several_joints_in_one_body_are_chained_in_order() -> None:
    """Two hinges in one body are both chain joints, in MJCF order, and FK still agrees."""
    model = compile_mjcf(
        """<body name="a" pos="0 0 0.2"><joint name="yaw" axis="0 0 1"/>
             <joint name="pitch" axis="0 1 0" pos="0 0 0.1"/><geom size=".1"/>
             <site name="tip" pos="0.3 0 0"/></body>"""
    )
    spec = extract_spec(model, "tip")
    assert spec.joint_names == ("yaw", "pitch")
    q = np.array([0.4, -0.7])
    np.testing.assert_allclose(
        HandFK(spec).forward(q), MujocoArm(model, spec).forward(q), atol=1e-15
    )


@pytest.mark.parametrize("joint", ['<joint type="ball" name="bad"/>', '<freejoint name="bad"/>'])
def test_ball_and_free_joints_on_the_chain_are_refused_by_name(joint: str) -> None:
    """A ball or free joint on the path cannot be a serial chain joint: the error names it."""
    model = compile_mjcf(f'<body name="a">{joint}<geom size=".1"/><site name="tip"/></body>')
    with pytest.raises(
        UnsupportedChainError, match=r"joint 'bad' in body 'a'.*supported: 'hinge', 'slide'"
    ):
        extract_spec(model, "tip")


def test_unknown_end_effector_lists_sites_and_bodies() -> None:
    """Asking for a missing end effector lists every site and body there is."""
    model = compile_mjcf('<body name="a"><joint/><geom size=".1"/><site name="s1"/></body>')
    with pytest.raises(UnknownEndEffectorError, match=r"'nope'; sites: 's1'; bodies: 'a'"):
        extract_spec(model, "nope")


def test_name_shared_by_a_site_and_a_body_must_be_disambiguated() -> None:
    """A name that is a site and a body is refused, and ``site:`` / ``body:`` pick one."""
    model = compile_mjcf(
        '<body name="x"><joint name="j"/><geom size=".1"/><site name="x" pos="0 0 1"/></body>'
    )
    with pytest.raises(AmbiguousEndEffectorError, match="'site:x' or 'body:x'"):
        extract_spec(model, "x")
    assert extract_spec(model, "site:x").end_effector_kind is FrameKind.SITE
    assert extract_spec(model, "body:x").end_effector_kind is FrameKind.BODY


def test_model_without_joints_is_refused() -> None:
    """An end effector with no joint above it is not an arm."""
    model = compile_mjcf('<body name="a"><geom size=".1"/><site name="tip"/></body>')
    with pytest.raises(
        UnsupportedChainError, match="no joint between the world and end effector 'tip'"
    ):
        extract_spec(model, "tip")


def test_model_name_is_the_mjcf_model_attribute() -> None:
    """The spec carries the ``<mujoco model=...>`` name."""
    assert model_name(compile_mjcf('<body name="a"><joint/><geom size=".1"/></body>')) == "tiny"


def test_unnamed_chain_elements_get_stable_names_that_every_back_end_resolves() -> None:
    """Unnamed joints and sites are named <joint i>/<site i>; MuJoCo FK finds them again."""
    model = compile_mjcf(
        """<body pos="0 0 .1"><joint axis="0 0 1"/><geom size=".1"/>
             <body pos=".2 0 0"><joint axis="0 1 0"/><geom size=".1"/>
               <site pos=".1 0 0"/></body></body>"""
    )
    spec = extract_spec(model, "<site 0>")
    assert spec.joint_names == ("<joint 0>", "<joint 1>")
    q = np.array([0.3, 0.4])
    np.testing.assert_allclose(
        MujocoArm(model, spec).forward(q), HandFK(spec).forward(q), atol=1e-15
    )


def test_errors_about_a_file_name_the_file() -> None:
    """Extraction errors name the MJCF file they are about, when given."""
    model = compile_mjcf('<body name="a"><joint/><geom size=".1"/></body>')
    with pytest.raises(UnknownEndEffectorError, match=r"bodies: 'a' \(in 'arm.xml'\)"):
        extract_spec(model, "nope", source="arm.xml")
