"""What both of ikpy's readers share: building the chain, its joints' ranges, its links' poses."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from arm_kinematics_gate.fk.ikpy_import import import_ikpy
from arm_kinematics_gate.readers.chain import Poses


def ikpy_chain(build: str, path: str | Path, elements: Sequence[str], *ignored: str) -> Any:
    """``ikpy.chain.Chain.<build>`` of a file along ``elements`` (its ``base_elements``).

    ``ignored``: messages of further warnings to silence while ikpy reads.
    """
    import_ikpy()
    from ikpy.chain import Chain

    with warnings.catch_warnings():
        # Without a mask ikpy marks its fixed links active and warns; the mask only
        # matters to ikpy's IK, and only FK is used here.
        warnings.filterwarnings("ignore", message=".*of type 'fixed' but set as active")
        for message in ignored:
            warnings.filterwarnings("ignore", message=message)
        return getattr(Chain, build)(str(path), base_elements=list(elements), symbolic=False)


class LinkPoses:
    """The base of both ikpy readings: their joints' ranges, the world poses of chosen links.

    Args:
        chain: the ikpy ``Chain``.
        joint_links: index of each arm joint's link, base to tip.
        frame_links: MuJoCo frame name -> index of the link whose frame it is.
        tip_link: index of the tip's link.
    """

    def __init__(
        self, chain: Any, joint_links: list[int], frame_links: dict[str, int], tip_link: int
    ) -> None:
        self.chain = chain
        self.joint_links = joint_links
        self.frame_links = frame_links
        self.tip_link = tip_link
        links = [chain.links[i] for i in joint_links]
        # A joint link's own axis is its rotation or translation axis.
        raw = [np.asarray(k.rotation if k.rotation is not None else k.translation) for k in links]
        self._axes = [a / np.linalg.norm(a) for a in (r.astype(float) for r in raw)]
        bounds = [k.bounds for k in links]
        # ikpy's bound of an unlimited side is None (URDF) or infinite (MJCF).
        self.lower = np.array([-np.inf if lo is None else float(lo) for lo, _ in bounds])
        self.upper = np.array([np.inf if hi is None else float(hi) for _, hi in bounds])

    def raw_poses(self, q: np.ndarray) -> Poses:
        """The links' poses at joint values q (N, n), in the chain's root frame.

        ikpy wants one value per link, fixed links included; the joints' links get q, the
        others 0 (ikpy ignores MJCF ``ref``: its q is MuJoCo's qpos as it is).
        """
        batch = np.atleast_2d(q)
        out = Poses.empty(batch.shape, self.frame_links)
        for i, row in enumerate(batch):
            full = np.zeros(len(self.chain.links))
            full[self.joint_links] = row
            poses = self.chain.forward_kinematics(full, full_kinematics=True)
            for k, (link, axis) in enumerate(zip(self.joint_links, self._axes, strict=True)):
                out.axes[i, k] = poses[link][:3, :3] @ axis
                out.anchors[i, k] = poses[link][:3, 3]
            for name, link in self.frame_links.items():
                out.frames[name][i] = poses[link]
            out.tip[i] = poses[self.tip_link]
        return out
