"""The chain as EAIK models it: its decomposition, or a refusal that says why there is none.

EAIK (the closed-form solver behind :mod:`arm_kinematics_gate.ik.analytic`) takes a revolute chain
as its joint axes and the offsets between their anchors at the reference configuration, and looks
for axes that are parallel or intersect in one of the patterns it has pre-solved (a spherical wrist,
three parallel axes, ...). Its tests are exact to round-off: two axes are parallel when ``|h_a x
h_b| <= 1e-13`` and two others intersect when ``|(h_a x h_b) . (p_b - p_a)| < 1e-9`` (EAIK's
double-precision thresholds). A file whose rotations are written to six digits (a 180-degree turn as
``-3.67321e-06 -1 0 0``; pi/2 as 1.5708 in a URDF it came from) misses them by microradians, and the
arm has no known decomposition; the refusal then names these near misses, so that the user can see
which joints are meant to be parallel or to meet.

EAIK is given every axis that is anti-parallel to an earlier one reversed (its angle negated):
its solvers for parallel axes take them to point the same way (ik-geo's ``three_parallel``,
which it builds on, has the same gauge assumption) and return wrong angles otherwise.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from eaik.pybindings import EAIK

from arm_kinematics_gate.errors import NoDecompositionError
from arm_kinematics_gate.ik.names import SolverName
from arm_kinematics_gate.model.types import JointType, KinematicSpec
from arm_kinematics_gate.transforms import homogeneous, quat_to_matrix

# A pose is six constraints: the decomposition solves six free joints.
FREE_JOINTS = 6
# EAIK's double-precision thresholds (its Robot constructor): |h_a x h_b| at or below this is
# parallel; |(h_a x h_b) . p_ab| below the other is intersecting.
EAIK_PARALLEL = 1e-13
EAIK_INTERSECTING = 1e-9
# Misses up to this (rad between axes, m between their lines) are reported: large enough for
# a rounded pi/2 written as 1.57 (8e-4 rad), small enough not to name a designed offset of
# the usual centimetres.
NEAR_MISS = 1e-3
_ITERATIVE = f"use an iterative solver such as {SolverName.OURS.value!r}"


@dataclass(frozen=True, eq=False)
class Decomposition:
    """A chain as EAIK is given it.

    Attributes:
        robot: the EAIK robot (decomposable or not).
        signs: (n,) +1, or -1 for a joint whose axis EAIK is given reversed: EAIK's angle of
            joint i is ``signs[i] * (q[i] - reference[i])``.
    """

    robot: Any
    signs: np.ndarray


def _screw_axes(spec: KinematicSpec) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The chain at its reference configuration: axes (n, 3), offsets (n + 1, 3) [m], rotation.

    The unit joint axes and the end effector's rotation (3, 3) in the world frame; the offsets
    are the first joint's anchor from the world origin, each anchor from the previous one, and
    the end effector from the last anchor.
    """
    pose = np.eye(4)
    axes: list[np.ndarray] = []
    anchors: list[np.ndarray] = []
    for frame in spec.frames:
        pose = pose @ homogeneous(quat_to_matrix(frame.rotation), frame.translation)
        # At the reference configuration every joint's own motion is the identity.
        for joint in frame.joints:
            axes.append(pose[:3, :3] @ np.asarray(joint.axis, float))
            anchors.append(pose[:3, :3] @ np.asarray(joint.anchor, float) + pose[:3, 3])
    points = np.array([*anchors, pose[:3, 3]])
    offsets = np.vstack([points[:1], np.diff(points, axis=0)])
    return np.array(axes), offsets, pose[:3, :3]


def _near_misses(spec: KinematicSpec, lock: Mapping[str, float]) -> list[str]:
    """Joint axes within :data:`NEAR_MISS` of parallel or intersecting but not exactly, said.

    The pairs are those EAIK's patterns are made of: neighbours and next-but-one neighbours
    among the free joints, but for a pair with a locked joint between them (the lock turns one
    against the other). In chain order.
    """
    axes, offsets, _ = _screw_axes(spec)
    anchors = np.cumsum(offsets[:-1], axis=0)
    names = spec.joint_names
    locked = {names.index(name) for name in lock}
    free = [i for i in range(len(names)) if i not in locked]
    found: list[str] = []
    for k, a in enumerate(free):
        for b in free[k + 1 : k + 3]:
            if any(a < i < b for i in locked):
                continue
            normal = np.cross(axes[a], axes[b])
            sine = float(np.linalg.norm(normal))
            if sine <= EAIK_PARALLEL:
                continue
            if sine < NEAR_MISS:
                angle = float(np.arcsin(sine))
                found.append(f"{names[a]} and {names[b]} are {angle:.2g} rad from parallel")
                continue
            product = abs(float(normal @ (anchors[b] - anchors[a])))
            if product >= EAIK_INTERSECTING and product / sine < NEAR_MISS:
                gap = product / sine
                found.append(f"the axes of {names[a]} and {names[b]} pass {gap:.2g} m apart")
    return found


def _axis_signs(axes: np.ndarray) -> np.ndarray:
    """(n,) -1 for each axis (n, 3) anti-parallel to an earlier one it is parallel to, else +1.

    Turning about -h by -theta is turning about h by theta: reversing an axis only negates its
    angle. EAIK's solver of three parallel axes returns wrong angles for anti-parallel ones
    (the ARX L5 with its turns written exactly: every output 1.6-1.7 m off the pose, and right
    once they point the same way), so each is reversed to point as the first of its parallel
    group does. Axes within :data:`NEAR_MISS` of parallel count as parallel: reversing is exact
    either way.
    """
    signs = np.ones(len(axes))
    for i in range(1, len(axes)):
        for j in range(i):
            if np.linalg.norm(np.cross(axes[j], axes[i])) < NEAR_MISS:
                signs[i] = signs[j] if axes[j] @ axes[i] > 0 else -signs[j]
                break
    return signs


def eaik_robot(spec: KinematicSpec, lock: Mapping[str, float]) -> Decomposition:
    """The EAIK robot of a revolute chain with six free joints (decomposable or not)."""
    axes, offsets, rotation = _screw_axes(spec)
    signs = _axis_signs(axes)
    locked = [spec.joint_names.index(name) for name in lock]
    values = zip(locked, lock.values(), strict=True)
    fixed = [(i, signs[i] * (value - spec.joints[i].reference)) for i, value in values]
    robot = EAIK.Robot((axes * signs[:, None]).T, offsets.T, rotation, fixed, True)
    return Decomposition(robot, signs)


def lockable_joints(spec: KinematicSpec) -> dict[str, float]:
    """Joints of a 7-joint revolute chain whose locking leaves a known decomposition.

    Each joint is tried at the middle of its range (its reference when unlimited).

    Returns:
        Joint name -> the value tried [rad], in chain order; empty when the chain does not
        have seven revolute joints or no single lock works.
    """
    if spec.n_joints != FREE_JOINTS + 1 or any(j.type is JointType.SLIDE for j in spec.joints):
        return {}
    tried = {j.name: j.reference if j.range is None else sum(j.range) / 2 for j in spec.joints}
    return {
        name: value
        for name, value in tried.items()
        if eaik_robot(spec, {name: value}).robot.has_known_decomposition()
    }


def decompose(spec: KinematicSpec, lock: Mapping[str, float]) -> Decomposition:
    """The chain as EAIK is given it, when it has a known decomposition.

    Args:
        spec: the chain.
        lock: joints held at a value [rad], by name, validated against the chain.

    Raises:
        NoDecompositionError: slide joints, a number of free joints other than six, or no
            known family; the message names the family found and any near misses.
    """
    slides = [j.name for j in spec.joints if j.type is JointType.SLIDE]
    if slides:
        raise NoDecompositionError(
            spec.model,
            f"{spec.n_joints}-joint chain with slide joints ({', '.join(slides)})",
            f"the decomposition solves revolute chains only; {_ITERATIVE}",
        )
    free = spec.n_joints - len(lock)
    locked = f" with {', '.join(lock)} locked" if lock else ""
    if free != FREE_JOINTS:
        family = f"{spec.n_joints}R{locked}, {free} free joints"
        if free < FREE_JOINTS:
            hint = f"a pose needs six free joints; {_ITERATIVE}"
        else:
            hint = (
                f"lock {free - FREE_JOINTS} joint(s): lock={{NAME: VALUE}}, or kinematics ik "
                f"--lock NAME=VALUE{_lock_hint(spec)}"
            )
        raise NoDecompositionError(spec.model, family, hint)
    decomposition = eaik_robot(spec, lock)
    robot = decomposition.robot
    if not robot.has_known_decomposition():
        misses = _near_misses(spec, lock)
        hint = _ITERATIVE + (_lock_hint(spec) if lock else "")
        if misses:
            hint = (
                f"nearly a pattern EAIK solves, but its tests are exact to round-off "
                f"(parallel to {EAIK_PARALLEL:g} rad, intersecting to {EAIK_INTERSECTING:g} m): "
                f"{', '.join(misses)} (rounded rotations in the file?); {hint}"
            )
        raise NoDecompositionError(spec.model, robot.get_kinematic_family() + locked, hint)
    return decomposition


def _lock_hint(spec: KinematicSpec) -> str:
    lockable = lockable_joints(spec)
    if not lockable:
        return " (no single joint's lock leaves a known decomposition)"
    return f" (locking one of {', '.join(lockable)} leaves a known decomposition)"
