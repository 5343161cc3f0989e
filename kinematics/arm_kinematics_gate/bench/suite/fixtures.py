"""The benchmarks' own fixtures: their context, the sampled set, the batch, FK configurations."""

from __future__ import annotations

import numpy as np
import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.bench.suite.cases import (
    BATCH_COUNT,
    BATCH_SEED,
    FK_BATCH,
    FK_SEED,
    KINDS,
    SAMPLED_COUNT,
    SAMPLED_SEED,
    Bench,
    TargetSets,
    fk_poses,
    fk_targets,
)
from arm_kinematics_gate.ik import default_seed
from arm_kinematics_gate.model.sampling import uniform_configs


@pytest.fixture
def bench(benchmark: BenchmarkFixture, pytestconfig: pytest.Config, arm: Arm) -> Bench:
    """The benchmark's fixture, the run's configuration, the arm and its zero seed."""
    return Bench(benchmark, pytestconfig, arm, default_seed(arm.spec))


@pytest.fixture(scope="session")
def sampled_targets(arm: Arm) -> TargetSets:
    """The sampled set (50 FK poses of joint vectors in the ranges), as positions and poses."""
    poses = fk_poses(arm, SAMPLED_SEED, SAMPLED_COUNT)
    return {kind: fk_targets(poses, kind) for kind in KINDS}


@pytest.fixture(scope="session")
def batch_targets(arm: Arm) -> TargetSets:
    """The throughput batch (1,000 more FK poses), as positions and poses."""
    poses = fk_poses(arm, BATCH_SEED, BATCH_COUNT)
    return {kind: fk_targets(poses, kind) for kind in KINDS}


@pytest.fixture(scope="session")
def fk_configs(arm: Arm) -> np.ndarray:
    """(1000, n) joint vectors drawn uniformly in the ranges, for the FK benchmarks."""
    return uniform_configs(arm.spec, np.random.default_rng(FK_SEED), FK_BATCH)
