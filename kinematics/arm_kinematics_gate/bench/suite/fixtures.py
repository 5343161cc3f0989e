"""The benchmarks' own fixtures: the zero seed, the sampled set, the batch, FK configurations."""

from __future__ import annotations

from typing import Literal

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.suite.cases import (
    BATCH_COUNT,
    BATCH_SEED,
    FK_BATCH,
    FK_SEED,
    SAMPLED_COUNT,
    SAMPLED_SEED,
)
from arm_kinematics_gate.ik import Target, default_seed
from arm_kinematics_gate.model.sampling import uniform_configs


@pytest.fixture(scope="session")
def zero_seed(arm: Arm) -> np.ndarray:
    """(n,) the chapter's zero seed (clipped into the joint ranges)."""
    return default_seed(arm.spec)


@pytest.fixture(scope="session")
def sampled_poses(arm: Arm) -> np.ndarray:
    """(50, 4, 4) end-effector poses of joint vectors drawn uniformly in the ranges."""
    q = uniform_configs(arm.spec, np.random.default_rng(SAMPLED_SEED), SAMPLED_COUNT)
    return arm.mujoco.forward(q)


@pytest.fixture(scope="session")
def sampled_targets(sampled_poses: np.ndarray) -> dict[Literal["position", "pose"], list[Target]]:
    """The sampled set as position targets and as full-pose targets."""
    return {
        "position": [Target(p[:3, 3]) for p in sampled_poses],
        "pose": [Target(p[:3, 3], p[:3, :3]) for p in sampled_poses],
    }


@pytest.fixture(scope="session")
def fk_configs(arm: Arm) -> np.ndarray:
    """(1000, n) joint vectors drawn uniformly in the ranges, for the FK benchmarks."""
    return uniform_configs(arm.spec, np.random.default_rng(FK_SEED), FK_BATCH)


@pytest.fixture(scope="session")
def batch_poses(arm: Arm) -> np.ndarray:
    """(1000, 4, 4) the throughput batch: end-effector poses of joint vectors in the ranges."""
    q = uniform_configs(arm.spec, np.random.default_rng(BATCH_SEED), BATCH_COUNT)
    return arm.mujoco.forward(q)


@pytest.fixture(scope="session")
def batch_targets(batch_poses: np.ndarray) -> list[Target]:
    """The throughput batch as position targets."""
    return [Target(p[:3, 3]) for p in batch_poses]


@pytest.fixture(scope="session")
def batch_pose_targets(batch_poses: np.ndarray) -> list[Target]:
    """The throughput batch as full-pose targets (for the pose-only closed-form rows)."""
    return [Target(p[:3, 3], p[:3, :3]) for p in batch_poses]
