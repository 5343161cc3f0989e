"""The arm fixtures of the shipped checks and benchmarks, and their parametrisation over arms.

The conftests of :mod:`arm_kinematics_gate.checks` and :mod:`arm_kinematics_gate.bench.suite` import
these, so the fixtures reach the checks and benchmarks alone, never the host repository's tests.
Every test that takes ``arm_config`` runs once per configured arm, its id naming the arm; tests that
take a task item (``task_target``, ``task_grid``, ``task_path``, ``task_region``) run once per arm
and item of that arm's task table, the id naming both. Fixtures are session-scoped, so an arm is
loaded once.

Nothing here reads as green without checking: a run with no arm configured, a missing or broken
spec and a malformed task table fail the tests of that arm; only an arm whose task table does
not exist (or lists no item of that kind) skips the task tests, saying where it looked.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.plugin import run_arms
from arm_kinematics_gate.config import ArmConfig
from arm_kinematics_gate.errors import KinematicsError
from arm_kinematics_gate.model.spec_file import SpecFile
from arm_kinematics_gate.model.task import TaskTable, find_task, task_path_for
from arm_kinematics_gate.model.workspace import outer_sphere
from arm_kinematics_gate.verify.junit import RecordFigure

# Stands in for the arm of a run that configured none, so its checks fail instead of being
# skipped as an empty parameter set.
NO_ARM = ArmConfig(Path("<no arm configured>"), name="no-arm")
# The task tables of the run's arms by spec file, each read once: the table, None where there is
# none, or the text of the error that a malformed one raised.
TASKS = pytest.StashKey[dict[Path, "TaskTable | str | None"]]()

# Task-item fixtures and the TaskTable attribute each one runs over.
TASK_ITEMS = {
    "task_target": "targets",
    "task_grid": "grids",
    "task_path": "paths",
    "task_region": "regions",
}


@dataclass(frozen=True)
class NoTaskItem:
    """Stands in for the task items of an arm that has none, or whose table cannot be read.

    Attributes:
        reason: what is missing or wrong.
        failure: True when the table exists but is malformed (the tests fail), False when
            there is nothing to check (the tests skip).
    """

    reason: str
    failure: bool = False


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    """Run every test once per configured arm (and task item), named by the arm.

    The hook of both conftests, which import it.
    """
    arms = run_arms(metafunc.config) or (NO_ARM,)
    kind = next((name for name in TASK_ITEMS if name in metafunc.fixturenames), None)
    if kind is not None:
        params = _task_params(metafunc.config, arms, TASK_ITEMS[kind])
        metafunc.parametrize(("arm_config", kind), params, indirect=True, scope="session")
    elif "arm_config" in metafunc.fixturenames:
        metafunc.parametrize(
            "arm_config", arms, ids=[a.name for a in arms], indirect=True, scope="session"
        )


def arm_task(config: pytest.Config, arm: ArmConfig) -> TaskTable | str | None:
    """The task table beside an arm's spec, read once per run.

    Returns:
        The table; None when the arm has no spec or no table beside it; the error's text when
        the table is malformed.
    """
    if arm.spec is None or arm is NO_ARM:
        return None
    tables = config.stash.setdefault(TASKS, {})
    if arm.spec not in tables:
        try:
            tables[arm.spec] = find_task(arm.spec)
        except KinematicsError as exc:
            tables[arm.spec] = str(exc)
    return tables[arm.spec]


def _task_params(config: pytest.Config, arms: Sequence[ArmConfig], attribute: str) -> list[Any]:
    """Every (arm, task item) pair of one kind, as parameters with ids ``<arm>-<item>``."""
    params = []
    kind = attribute.removesuffix("s")
    for arm in arms:
        table = arm_task(config, arm)
        items: Sequence[Any]
        if arm.spec is None or arm is NO_ARM:
            items = [NoTaskItem("no spec file, so no task table beside it")]
        elif isinstance(table, str):
            items = [NoTaskItem(table, failure=True)]
        elif table is None:
            items = [NoTaskItem(f"no task table (looked for {task_path_for(arm.spec)})")]
        else:
            found = getattr(table, attribute)
            items = found or [NoTaskItem(f"{task_path_for(arm.spec)} lists no {kind}")]
        for item in items:
            label = f"no-{kind}" if isinstance(item, NoTaskItem) else item.name
            params.append(pytest.param(arm, item, id=f"{arm.name}-{label}"))
    return params


def drop_redundant_task_skips(items: list[pytest.Item]) -> None:
    """Drop the task tests past the first, per test function and arm, that would only skip.

    A test parametrised by solver as well as by task item would otherwise skip once per
    solver for an arm without a task table; the one kept says why. They are not reported as
    deselected: nobody deselected them, there is nothing to check. Call it from
    ``pytest_collection_modifyitems``.
    """
    seen: set[tuple[object, str]] = set()
    kept = []
    for item in items:
        callspec = getattr(item, "callspec", None)
        params = {} if callspec is None else callspec.params
        skips = [v for k, v in params.items() if k in TASK_ITEMS and isinstance(v, NoTaskItem)]
        if skips and not skips[0].failure:
            key = (getattr(item, "function", None), params["arm_config"].name)
            if key in seen:
                continue
            seen.add(key)
        kept.append(item)
    items[:] = kept


@pytest.fixture(scope="session")
def arm_config(request: pytest.FixtureRequest) -> ArmConfig:
    """The arm as configured (one parameter per arm of the run)."""
    config: ArmConfig = request.param
    if config is NO_ARM:
        pytest.fail(
            "no arm configured: list its spec in [tool.kinematics] specs of pyproject.toml "
            "(kinematics init MJCF --ee NAME does it) or pass --spec",
            pytrace=False,
        )
    return config


@pytest.fixture(scope="session")
def arm(arm_config: ArmConfig) -> Arm:
    """The arm, loaded once: its spec file, compiled model and chain (FKs built on first use)."""
    try:
        return Arm.configured(arm_config)
    except KinematicsError as exc:
        problem = str(exc)
    # Outside the except: the failure is this line alone, not chained to the error it reports.
    pytest.fail(f"arm {arm_config.name!r}: {problem}", pytrace=False)


@pytest.fixture(scope="session")
def reviewed_spec_file(arm: Arm) -> SpecFile:
    """The reviewed spec file the MJCF is gated against (a failure when there is none)."""
    if arm.reviewed is None:
        pytest.fail(
            f"arm {arm.name!r} has no reviewed spec: make one with "
            f"`kinematics init {arm.mjcf} --ee {arm.spec.end_effector}`, review "
            "and commit it, then pass it with --spec or list it in [tool.kinematics] specs",
            pytrace=False,
        )
    return arm.reviewed


@pytest.fixture(scope="session")
def task_table(request: pytest.FixtureRequest, arm_config: ArmConfig) -> TaskTable | None:
    """The arm's task table, or None when it has none (a malformed one fails)."""
    table = arm_task(request.config, arm_config)
    if isinstance(table, str):
        pytest.fail(f"arm {arm_config.name!r}: {table}", pytrace=False)
    return table


def _task_item_fixture(name: str, what: str) -> Any:
    """The session fixture ``name``: one item of the arm's task table, one parameter each."""

    def item(request: pytest.FixtureRequest) -> Any:
        if isinstance(request.param, NoTaskItem):
            if request.param.failure:
                pytest.fail(request.param.reason, pytrace=False)
            pytest.skip(request.param.reason)
        return request.param

    item.__doc__ = f"One {what} of the arm's task table."
    return pytest.fixture(scope="session", name=name)(item)


task_target = _task_item_fixture("task_target", "named target (a TaskTarget)")
task_grid = _task_item_fixture("task_grid", "named grid (a TaskGrid)")
task_path = _task_item_fixture("task_path", "straight path (a TaskPath)")
task_region = _task_item_fixture("task_region", "segment box (a TaskRegion)")


@pytest.fixture(scope="session")
def workspace(arm: Arm) -> tuple[np.ndarray, float]:
    """Centre [m] and radius [m] of the arm's outer workspace sphere (skips if unbounded)."""
    centre, radius = outer_sphere(arm.spec)
    if not np.isfinite(radius):
        pytest.skip("the workspace is unbounded (an unlimited slide joint on the chain)")
    return centre, radius


@pytest.fixture
def record_figure(request: pytest.FixtureRequest) -> RecordFigure:
    """Record a measured figure on the test (a JUnit property ``kinematics verify`` reports).

    Unlike pytest's ``record_property`` it does not warn under the ``xunit2`` JUnit family,
    which still writes the properties.
    """
    return lambda name, value: request.node.user_properties.append((name, value))
