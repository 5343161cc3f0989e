"""A sphere that contains every end-effector position the chain can reach."""

from __future__ import annotations

import numpy as np

from arm_kinematics_gate.model.types import JointType, KinematicSpec
from arm_kinematics_gate.transforms import homogeneous, quat_to_matrix


def outer_sphere(spec: KinematicSpec) -> tuple[np.ndarray, float]:
    """Centre and radius of a sphere holding the whole reachable workspace.

    The first joint's anchor does not move, whatever q is; every later offset (frame
    translations, joint anchors entering and leaving, slide strokes) can at most add its length.
    So ``|FK(q) - centre| <= radius`` for every q, and a target farther than ``radius`` from the
    centre is out of reach by at least the difference.

    Returns:
        The (3,) centre [m] and the radius [m] (inf if a slide joint on the chain is unlimited).
    """
    prefix = np.eye(4)
    centre: np.ndarray | None = None
    radius = 0.0
    for frame in spec.frames:
        if centre is None:
            prefix = prefix @ homogeneous(quat_to_matrix(frame.rotation), frame.translation)
        else:
            radius += float(np.linalg.norm(frame.translation))
        for joint in frame.joints:
            anchor = float(np.linalg.norm(joint.anchor))
            if centre is None:
                centre = (prefix @ np.r_[joint.anchor, 1.0])[:3]
                radius += anchor
            else:
                radius += 2 * anchor
            if joint.type is JointType.SLIDE:
                limits = joint.range
                stroke = np.inf if limits is None else max(abs(limits[0]), abs(limits[1]))
                radius += float(stroke) + abs(joint.reference)
    assert centre is not None, "a KinematicSpec from extract_spec always has a joint"
    return centre, radius
