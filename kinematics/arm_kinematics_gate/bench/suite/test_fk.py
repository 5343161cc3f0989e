"""Forward kinematics timed per configuration, each back end checked against MuJoCo's FK.

ikpy, MuJoCo and the hand FK evaluate one configuration per call; the batched hand FK
evaluates 1,000 per call and the report divides by 1,000.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.schema import CONTROL_ROW, Group, fk_extra_info
from arm_kinematics_gate.bench.suite.cases import FK_BATCH
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M, FK_ROTATION_RAD
from arm_kinematics_gate.transforms import rotation_angle

pytestmark = pytest.mark.benchmark(group=Group.FK.value)

_SINGLE: dict[str, Callable[[Arm], Callable[[np.ndarray], np.ndarray]]] = {
    "ikpy": lambda arm: arm.ikpy.forward,
    CONTROL_ROW: lambda arm: arm.mujoco.forward,
    "hand": lambda arm: arm.hand.forward,
}


def _agreement(poses: np.ndarray, reference: np.ndarray) -> float:
    """Largest position difference [m], after checking the rotations agree to round-off."""
    assert np.max(rotation_angle(poses[..., :3, :3], reference[..., :3, :3])) <= FK_ROTATION_RAD
    return float(np.max(np.linalg.norm(poses[..., :3, 3] - reference[..., :3, 3], axis=-1)))


@pytest.mark.parametrize("backend", list(_SINGLE))
def test_single_configuration_fk(
    benchmark: BenchmarkFixture, arm: Arm, fk_configs: np.ndarray, backend: str
) -> None:
    """One configuration per call; every back end agrees with MuJoCo to round-off."""
    q = fk_configs[0]
    pose = benchmark(_SINGLE[backend](arm), q)
    error = None if backend == CONTROL_ROW else _agreement(pose, arm.mujoco.forward(q))
    benchmark.extra_info.update(fk_extra_info(backend, 1, error))
    assert error is None or error <= FK_POSITION_M


def test_batched_hand_fk(benchmark: BenchmarkFixture, arm: Arm, fk_configs: np.ndarray) -> None:
    """1,000 configurations per vectorised call, all agreeing with MuJoCo to round-off."""
    poses = benchmark(arm.hand.forward, fk_configs)
    error = _agreement(poses, arm.mujoco.forward(fk_configs))
    benchmark.extra_info.update(fk_extra_info("hand-batched", FK_BATCH, error))
    assert poses.shape == (FK_BATCH, 4, 4)
    assert error <= FK_POSITION_M
