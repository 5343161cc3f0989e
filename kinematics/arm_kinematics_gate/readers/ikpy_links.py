"""Poses of an ikpy chain's links at MuJoCo joint values (both of ikpy's readers share this)."""

from __future__ import annotations

from typing import Any

import numpy as np

from arm_kinematics_gate.readers.chain import Poses


def link_axis(link: Any) -> np.ndarray:
    """Unit axis of an ikpy joint link in its own frame (its rotation or translation axis)."""
    axis = link.rotation if link.rotation is not None else link.translation
    arr = np.asarray(axis, dtype=float)
    return arr / np.linalg.norm(arr)


class LinkPoses:
    """World poses of chosen links of an ikpy chain, batched over configurations.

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
        self._axes = [link_axis(chain.links[i]) for i in joint_links]

    def poses(self, q: np.ndarray) -> Poses:
        """The links' poses at joint values q (N, n), in the chain's root frame.

        ikpy wants one value per link, fixed links included; the joints' links get q, the
        others 0 (ikpy ignores MJCF ``ref``: its q is MuJoCo's qpos as it is).
        """
        batch = np.atleast_2d(q)
        count, n = batch.shape
        out = Poses.empty(count, n, self.frame_links)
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
