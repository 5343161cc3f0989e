"""Benchmark fixtures, and the machine information every run carries.

The arm fixtures are the checks' (:mod:`arm_kinematics_gate.checks.fixtures`): every benchmark runs
on each configured arm (``kinematics bench`` configures one per run with ``--spec`` or ``--mjcf`` /
``--ee``), the task-target benchmarks on each target of that arm's task table.
"""

from __future__ import annotations

from collections.abc import Generator
from typing import Any

import pytest

from arm_kinematics_gate.bench.machine import MACHINE_KEY, collect_machine_info
from arm_kinematics_gate.bench.results import RUN_KEY, SKIPPED_KEY
from arm_kinematics_gate.bench.suite.fixtures import (  # noqa: F401  (fixtures: pytest finds them here)
    batch_pose_targets,
    batch_poses,
    batch_targets,
    fk_configs,
    sampled_poses,
    sampled_targets,
    zero_seed,
)
from arm_kinematics_gate.checks.fixtures import (  # noqa: F401  (fixtures: pytest finds them here)
    arm,
    arm_config,
    drop_redundant_task_skips,
    parametrize_arms,
    task_target,
)

# Collected at configuration, before any benchmark runs, so the load average is the machine's
# own and not ours.
_MACHINE = pytest.StashKey[dict[str, Any]]()
# The benchmarks skipped (a peer's extra not installed, a target without orientation), kept for
# the JSON so that the report says which rows are absent and why.
_SKIPPED = pytest.StashKey[list[dict[str, str]]]()


def pytest_configure(config: pytest.Config) -> None:
    config.stash[_MACHINE] = collect_machine_info()
    config.stash[_SKIPPED] = []


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(
    item: pytest.Item, call: pytest.CallInfo[None]
) -> Generator[None, pytest.TestReport, pytest.TestReport]:
    report = yield
    if report.skipped and isinstance(report.longrepr, tuple):
        reason = str(report.longrepr[2]).removeprefix("Skipped: ")
        item.config.stash[_SKIPPED].append({"test": item.name, "reason": reason})
    return report


def pytest_benchmark_update_json(
    config: pytest.Config, benchmarks: list[Any], output_json: dict[str, Any]
) -> None:
    output_json[RUN_KEY] = {SKIPPED_KEY: config.stash[_SKIPPED]}


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    parametrize_arms(metafunc)


def pytest_benchmark_update_machine_info(
    config: pytest.Config, machine_info: dict[str, Any]
) -> None:
    machine_info[MACHINE_KEY] = config.stash[_MACHINE]


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    drop_redundant_task_skips(items)
