"""Benchmark fixtures, the reference timed next to every row, and what every run records.

The arm fixtures are the checks' (:mod:`arm_kinematics_gate.checks.fixtures`): every benchmark runs
on each configured arm (``kinematics bench`` configures one per run with ``--spec`` or ``--mjcf`` /
``--ee``), the task-target benchmarks on each target of that arm's task table. Around each timed
benchmark the reference workload (:mod:`arm_kinematics_gate.bench.reference`) is timed, into the
row's ``extra_info``; ``KINEMATICS_BENCH_SLOWDOWN`` (:mod:`.slowdown`) slows one solver down.
"""

from __future__ import annotations

import os
from collections.abc import Generator
from typing import Any

import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from arm_kinematics_gate.bench.machine import MACHINE_KEY, collect_machine_info, load_average
from arm_kinematics_gate.bench.reference import ReferenceWorkload
from arm_kinematics_gate.bench.results import REFERENCE_KEY, RUN_KEY, SKIPPED_KEY
from arm_kinematics_gate.bench.suite.fixtures import (  # noqa: F401  (fixtures: pytest finds them here)
    batch_targets,
    bench,
    fk_configs,
    sampled_targets,
)
from arm_kinematics_gate.bench.suite.slowdown import VARIABLE, Slowdown
from arm_kinematics_gate.checks.fixtures import (  # noqa: F401  (fixtures, hooks: pytest finds them here)
    arm,
    arm_config,
    drop_redundant_task_skips,
    pytest_generate_tests,
    task_target,
)
from arm_kinematics_gate.errors import KinematicsError
from arm_kinematics_gate.ik import make_solver

# Collected at configuration, before any benchmark runs, so the load average is the machine's
# own and not ours.
_MACHINE = pytest.StashKey[dict[str, Any]]()
# The benchmarks skipped (a peer's extra not installed, a target without orientation), kept for
# the JSON so that the report says which rows are absent and why.
_SKIPPED = pytest.StashKey[list[dict[str, str]]]()
# The solver that KINEMATICS_BENCH_SLOWDOWN slows down, or None.
_SLOWDOWN = pytest.StashKey[Slowdown | None]()


def pytest_addoption(parser: pytest.Parser) -> None:
    # Given by kinematics bench to each of its passes; a run started by hand is one pass.
    group = parser.getgroup("kinematics bench")
    group.addoption("--bench-pass", default="1/1", help="K/N: this run is pass K of N")


def pytest_configure(config: pytest.Config) -> None:
    config.stash[_MACHINE] = collect_machine_info()
    config.stash[_SKIPPED] = []
    value = os.environ.get(VARIABLE)
    try:
        config.stash[_SLOWDOWN] = None if value is None else Slowdown.parse(value)
    except KinematicsError as exc:
        raise pytest.UsageError(str(exc)) from None


@pytest.fixture(scope="session")
def reference_workload() -> ReferenceWorkload:
    """The reference kernels, built once."""
    return ReferenceWorkload()


@pytest.fixture(autouse=True)
def reference_next_to_the_row(
    request: pytest.FixtureRequest,
) -> Generator[None, None, None]:
    """Time the reference workload just before and just after a timed benchmark."""
    benchmark: BenchmarkFixture | None = (
        request.getfixturevalue("benchmark") if "benchmark" in request.fixturenames else None
    )
    if benchmark is None or benchmark.disabled:
        yield
        return
    workload: ReferenceWorkload = request.getfixturevalue("reference_workload")
    before = workload.measure()
    yield
    after = workload.measure()
    benchmark.extra_info[REFERENCE_KEY] = {k: before[k] + after[k] for k in before}


@pytest.fixture(autouse=True)
def slowed_solver(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> None:
    """With KINEMATICS_BENCH_SLOWDOWN set, the named solver's class solves that much slower."""
    slowdown = request.config.stash[_SLOWDOWN]
    if slowdown is None or "arm" not in request.fixturenames:
        return
    solver_class = type(make_solver(slowdown.solver, request.getfixturevalue("arm")))
    monkeypatch.setattr(solver_class, "solve", slowdown.wrap(solver_class.solve))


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


def pytest_benchmark_update_machine_info(
    config: pytest.Config, machine_info: dict[str, Any]
) -> None:
    # Called when the run ends: the load then is the load after.
    collected: dict[str, Any] = config.stash[_MACHINE]
    machine_info[MACHINE_KEY] = {**collected, "load_average_after": load_average()}


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    drop_redundant_task_skips(items)
