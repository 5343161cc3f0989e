"""What the ``fk`` and ``ik`` commands print: plain text for people, JSON for programs.

Also the ``ik`` target's orientation, read from its ``--quat`` or ``--rpy`` option.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from arm_kinematics_gate.errors import TargetError
from arm_kinematics_gate.ik import IKResult, PoseSolutions, SolverName, Target
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.transforms import quat_to_matrix, rpy_matrix


def emit(as_json: bool, fields: dict[str, Any], text: str) -> None:
    """Print ``fields`` as one line of JSON when ``as_json``, else ``text``."""
    sys.stdout.write(json.dumps(fields) + "\n" if as_json else text)


def pose_fields(spec: KinematicSpec, q: np.ndarray, pose: np.ndarray) -> dict[str, Any]:
    """The ``fk --json`` fields of an end-effector pose.

    Args:
        spec: the chain.
        q: (n,) joint values [rad or m].
        pose: (4, 4) end-effector pose in the world frame [m].

    Returns:
        model, end_effector, joint_names, q, position_m (3,), rotation (3x3, rows) and
        quaternion_wxyz (4,).
    """
    return {
        "model": spec.model,
        "end_effector": spec.end_effector,
        "joint_names": list(spec.joint_names),
        "q": [float(v) for v in q],
        "position_m": [float(v) for v in pose[:3, 3]],
        "rotation": [[float(v) for v in row] for row in pose[:3, :3]],
        "quaternion_wxyz": _quaternion(pose[:3, :3]),
    }


def pose_text(fields: dict[str, Any]) -> str:
    """The pose of :func:`pose_fields` as lines for a terminal."""
    rows = "\n".join("  " + _numbers(row) for row in fields["rotation"])
    return (
        f"{fields['model']}: end effector {fields['end_effector']!r} (MuJoCo FK)\n"
        f"position [m]: {_numbers(fields['position_m'])}\n"
        f"quaternion (w x y z): {_numbers(fields['quaternion_wxyz'])}\n"
        f"rotation matrix:\n{rows}\n"
    )


def ik_orientation(quat: Sequence[float] | None, rpy: Sequence[float] | None) -> np.ndarray | None:
    """The ``ik`` target's rotation (3, 3) from ``--quat W X Y Z`` or ``--rpy R P Y`` [rad].

    Raises:
        TargetError: a quaternion of zero length, or non-finite values.
    """
    if rpy is not None:
        if not np.all(np.isfinite(rpy)):
            raise TargetError(f"--rpy has non-finite values {list(rpy)}")
        return rpy_matrix(*rpy)
    if quat is None:
        return None
    q = np.asarray(quat, dtype=float)
    if not np.all(np.isfinite(q)):
        raise TargetError(f"--quat has non-finite values {q.tolist()}")
    if np.linalg.norm(q) < 1e-12:
        raise TargetError(f"--quat {q.tolist()} has zero length (no rotation)")
    return quat_to_matrix(q)


def _target_fields(target: Target) -> dict[str, Any]:
    """The target [m] (and its quaternion, for a pose) as JSON fields."""
    fields: dict[str, Any] = {"target_m": [float(v) for v in target.position]}
    if target.rotation is not None:
        fields["target_quaternion_wxyz"] = _quaternion(target.rotation)
    return fields


def _quaternion(rotation: np.ndarray) -> list[float]:
    """A (3, 3) rotation as its unit quaternion w x y z (MuJoCo's mju_mat2Quat)."""
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rotation).reshape(9))
    return [float(v) for v in quat]


def ik_fields(result: IKResult, target: Target) -> dict[str, Any]:
    """The ``ik --json`` fields: the result's own fields plus the target."""
    return {**result.to_json_dict(), **_target_fields(target)}


def ik_all_fields(solutions: PoseSolutions) -> dict[str, Any]:
    """The ``ik --all --json`` fields: counts, the target, and a ``solutions`` list."""
    return {
        "solver": SolverName.ANALYTIC.value,
        **solutions.to_json_dict(),
        **_target_fields(solutions.target),
    }


def _result_line(result: IKResult) -> str:
    """Whether the result converged, and its errors [m, rad]."""
    verdict = "converged" if result.converged else "NOT converged"
    errors = f"error {result.position_error:.3g} m"
    if result.orientation_error is not None:
        errors += f", {result.orientation_error:.3g} rad"
    return f"{verdict}: {errors} (MuJoCo FK)"


def _joints(spec: KinematicSpec, q: np.ndarray) -> str:
    """``name=value`` of each joint of q (n,) [rad or m]."""
    return ", ".join(f"{n}={v:.12g}" for n, v in zip(spec.joint_names, q, strict=True))


def ik_text(result: IKResult, spec: KinematicSpec) -> str:
    """An IK result as lines for a terminal."""
    tolerance = f"{result.tolerance:g} m"
    if result.orientation_tolerance is not None:
        tolerance += f", {result.orientation_tolerance:g} rad"
    bounds = "inside the joint limits" if result.within_bounds else "OUTSIDE the joint limits"
    return (
        f"{result.solver}: {_result_line(result)}, tolerance {tolerance}, "
        f"{result.iterations} iterations, {result.restarts} restarts\n"
        f"q [rad or m]: {_joints(spec, result.q)}\n"
        f"q is {bounds}\n"
    )


def ik_all_text(solutions: PoseSolutions, spec: KinematicSpec) -> str:
    """Every solution of a pose as lines for a terminal, branch by branch."""
    counts = solutions.to_json_dict()
    lines = [
        f"analytic ({solutions.family}): {counts['branches']} branches "
        f"({counts['branches_within_limits']} within the joint limits), "
        f"{counts['least_squares_outputs']} least-squares outputs; {len(solutions.solutions)} "
        f"solutions, {len(solutions.converged)} converged"
    ]
    for branch in solutions.branches:
        kind = "least-squares output" if branch.least_squares else "branch"
        where = "" if branch.within_limits else ", OUTSIDE the joint limits"
        lines.append(f"{kind} {branch.index}: {len(branch.solutions)} solutions{where}")
        lines += [f"  {_result_line(s)}; q [rad]: {_joints(spec, s.q)}" for s in branch.solutions]
    return "\n".join(lines) + "\n"


def _numbers(values: list[float]) -> str:
    """The values, space-separated, to 12 significant digits."""
    return " ".join(f"{v:.12g}" for v in values)
