"""The ikpy chain built from a spec, and the helpers that hide ikpy's full-length vectors."""

from __future__ import annotations

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import JointVectorError
from arm_kinematics_gate.fk.ikpy_fk import TOOL_LINK, IkpyArm
from arm_kinematics_gate.fk.ikpy_import import import_ikpy
from arm_kinematics_gate.model.sampling import uniform_configs


def test_chain_is_origin_then_one_link_per_joint_then_the_fixed_tool(arm: Arm) -> None:
    """OriginLink, one active URDFLink per joint with the joint's bounds, fixed tool last."""
    import_ikpy()  # the guard first: a plain `import ikpy` would start its analytics thread
    from ikpy.link import OriginLink, URDFLink

    links = arm.ikpy.chain.links
    n = arm.spec.n_joints
    assert isinstance(links[0], OriginLink)
    assert [link.name for link in links[1:-1]] == list(arm.spec.joint_names)
    assert all(isinstance(link, URDFLink) for link in links[1:])
    # ikpy's bounds are the joint ranges as seen through to_full (ikpy's own joint values).
    limited = np.isfinite(arm.spec.lower) & np.isfinite(arm.spec.upper)
    lower_full = arm.ikpy.to_full(np.where(limited, arm.spec.lower, 0.0))[1 : n + 1]
    upper_full = arm.ikpy.to_full(np.where(limited, arm.spec.upper, 0.0))[1 : n + 1]
    for i, link in enumerate(links[1:-1]):
        expected = (lower_full[i], upper_full[i]) if limited[i] else (-np.inf, np.inf)
        assert tuple(link.bounds) == expected
    assert (links[-1].name, links[-1].joint_type) == (TOOL_LINK, "fixed")
    assert list(arm.ikpy.chain.active_links_mask) == [False] + [True] * n + [False]


def test_full_length_vector_round_trips(arm: Arm) -> None:
    """to_full pads to ikpy's one-value-per-link vector; from_full recovers q to the last bit."""
    q = uniform_configs(arm.spec, np.random.default_rng(9), 1)[0]
    full = arm.ikpy.to_full(q)
    assert full.shape == (len(arm.ikpy.chain.links),)
    # (q - reference) + reference may round by one ulp of the larger of the two.
    reference = np.array([j.reference for j in arm.spec.joints])
    ulp = np.spacing(np.maximum(np.abs(q), np.abs(reference)))
    assert np.all(np.abs(arm.ikpy.from_full(full) - q) <= ulp)


def test_passing_ikpy_full_length_vector_is_refused_with_the_reason(arm: Arm) -> None:
    """The chapter's trap: a full-length vector where n joint values belong is a typed error."""
    with pytest.raises(JointVectorError, match="not ikpy's full-length vector"):
        arm.ikpy.forward(np.zeros(len(arm.ikpy.chain.links)))


def test_chain_without_tool_ends_at_the_last_joint(arm: Arm) -> None:
    """Without the tool link the chain has n + 1 links and no fixed link at the end."""
    bare = IkpyArm(arm.spec, tool_link=False)
    assert len(bare.chain.links) == arm.spec.n_joints + 1
    assert bare.chain.links[-1].name == arm.spec.joint_names[-1]
