"""An ikpy ``Chain`` built from a spec, and helpers that hide ikpy's joint-vector convention.

ikpy wants one value per *link*, fixed links included: ``[origin, q_1 .. q_n, tool]``. Users
of this module pass the n joint values only; :class:`IkpyArm` pads and strips. Jointless
bodies, joint anchors and the end-effector frame are folded into link origins; the fixed tool
link comes last, without which the last joint could not move the end effector at all.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.fk.ikpy_import import import_ikpy
from arm_kinematics_gate.model.types import JointType, KinematicSpec
from arm_kinematics_gate.readers.chain import xyz_rpy
from arm_kinematics_gate.transforms import homogeneous, quat_to_matrix

TOOL_LINK = "end_effector_offset"


class IkpyArm:
    """A spec's chain as an ikpy ``Chain``.

    Args:
        spec: the chain.
        tool_link: append the fixed link from the last joint to the end effector. Without it
            ikpy's end point is the last joint's anchor (the chapter's "J6 does nothing" trap).

    Attributes:
        chain: the ikpy ``Chain``: OriginLink, one URDFLink per joint, then the tool link.
    """

    def __init__(self, spec: KinematicSpec, *, tool_link: bool = True) -> None:
        self.spec, self.tool_link = spec, tool_link
        self._reference = np.array([j.reference for j in spec.joints])
        # Imported here, through the guard, not at module import: importing this module has no
        # side effect, and commands that never build a chain never import ikpy.
        import_ikpy()
        from ikpy.chain import Chain
        from ikpy.link import OriginLink

        links: list[Any] = [OriginLink()]
        pending = np.eye(4)
        for frame in spec.frames:
            pending = pending @ homogeneous(quat_to_matrix(frame.rotation), frame.translation)
            for joint in frame.joints:
                lo, hi = (-np.inf, np.inf) if joint.range is None else joint.range
                bounds = (lo - joint.reference, hi - joint.reference)
                if joint.type is JointType.HINGE:
                    origin = pending @ homogeneous(np.eye(3), joint.anchor)
                    links.append(_link(joint.name, origin, bounds, "revolute", joint.axis))
                    pending = homogeneous(np.eye(3), -np.asarray(joint.anchor))
                else:
                    links.append(_link(joint.name, pending, bounds, "prismatic", joint.axis))
                    pending = np.eye(4)
        if tool_link:
            links.append(_link(TOOL_LINK, pending, None))
        mask = [False] + [True] * spec.n_joints + ([False] if tool_link else [])
        self.chain = Chain(name=spec.model, links=links, active_links_mask=mask)

    def to_full(self, q: npt.ArrayLike) -> np.ndarray:
        """Ikpy's full-length joint vector for joint values q (n,) [rad or m]."""
        arr = self.spec.check_q(q).reshape(self.spec.n_joints)
        tail = [0.0] if self.tool_link else []
        return np.concatenate([[0.0], arr - self._reference, tail])

    def from_full(self, full: npt.ArrayLike) -> np.ndarray:
        """Joint values (n,) [rad or m] from ikpy's full-length vector."""
        arr = np.asarray(full, dtype=float)
        return arr[1 : 1 + self.spec.n_joints] + self._reference

    def forward(self, q: npt.ArrayLike) -> np.ndarray:
        """World pose (4, 4) [m] of the end effector at q (n,) [rad or m]; (N, 4, 4) at (N, n)."""
        arr = self.spec.check_q(q)
        poses = np.array(
            [self.chain.forward_kinematics(self.to_full(row)) for row in np.atleast_2d(arr)]
        )
        return poses[0] if arr.ndim == 1 else poses


def _link(
    name: str,
    origin: np.ndarray,
    bounds: tuple[float, float] | None,
    joint_type: str = "fixed",
    axis: npt.ArrayLike | None = None,
) -> Any:
    """A URDF link at ``origin`` (4, 4), turning (revolute) or sliding (prismatic) along axis."""
    from ikpy.link import URDFLink  # imported by IkpyArm through the guard already

    vector = None if axis is None else np.asarray(axis, float)
    return URDFLink(
        name=name,
        origin_translation=origin[:3, 3],
        origin_orientation=xyz_rpy(origin)[3:],
        rotation=vector if joint_type == "revolute" else None,
        translation=vector if joint_type == "prismatic" else None,
        bounds=bounds,
        joint_type=joint_type,
    )
