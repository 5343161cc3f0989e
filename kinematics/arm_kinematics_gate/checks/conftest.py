"""Hooks of the shipped checks, and their fixtures; a conftest, so they reach the checks alone.

The fixtures and the parametrisation over the configured arms are
:mod:`arm_kinematics_gate.checks.fixtures` (shared with the benchmarks). Each check records its
docstring's first line and, for hypothesis checks, the number of examples it ran
(``kinematics verify`` reads both from the JUnit XML); warnings raised in this package, and
numpy's floating-point warnings, are errors inside the checks whatever the host repository's
own filters say.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Generator
from pathlib import Path
from typing import Any

import pytest

from arm_kinematics_gate.checks.fixtures import (  # noqa: F401  (fixtures, hooks: pytest finds them here)
    arm,
    arm_config,
    drop_redundant_task_skips,
    pytest_generate_tests,
    record_figure,
    reviewed_spec_file,
    task_grid,
    task_path,
    task_region,
    task_table,
    task_target,
    workspace,
)
from arm_kinematics_gate.checks.plugin import CHECKS_DIR, MARKER, PACKAGE
from arm_kinematics_gate.verify.junit import DESCRIPTION, EXAMPLES

# Warnings the checks turn into errors: this package's own, and numpy's overflow / invalid
# value (a real numerical fault). Third-party deprecations stay warnings in a host repository.
# The module of the spec gate, the check that runs first.
GATE_MODULE = "test_spec_gate.py"
STRICT_WARNINGS = (rf"error:::{PACKAGE}\b", "error::RuntimeWarning")


def _is_check(item: pytest.Item) -> bool:
    return CHECKS_DIR in Path(item.path).resolve().parents


def _gate_first(items: list[pytest.Item]) -> None:
    """Put the spec gate of every arm before any other check, each in the checks' own slots.

    A kinematic edit is then the first failure a user sees, with ``-x`` too; the host's own
    tests keep their places.
    """
    slots = [i for i, item in enumerate(items) if _is_check(item)]
    checks = sorted((items[i] for i in slots), key=lambda item: item.path.name != GATE_MODULE)
    for slot, item in zip(slots, checks, strict=True):
        items[slot] = item


# Last: pytest groups the items by the arm (a session-scoped parameter) before this runs.
@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Gate first; mark the checks, record their docstrings, make their own warnings errors.

    A task check of an arm with nothing of that kind to check is kept once (its skip says
    why), not once per solver.
    """
    drop_redundant_task_skips(items)
    _gate_first(items)
    for item in items:
        if not (isinstance(item, pytest.Function) and _is_check(item)):
            continue
        item.add_marker(MARKER)
        for rule in STRICT_WARNINGS:
            item.add_marker(pytest.mark.filterwarnings(rule))
        doc = inspect.getdoc(item.function)
        if doc:
            item.user_properties.append((DESCRIPTION, doc.splitlines()[0]))


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item: pytest.Item) -> Generator[None, None, None]:
    """Count the examples a hypothesis check runs, and record the count as a property."""
    handle = getattr(item.obj, "hypothesis", None) if isinstance(item, pytest.Function) else None
    if handle is None or not _is_check(item):
        return (yield)
    inner = handle.inner_test
    count = 0

    # ``test.hypothesis.inner_test`` is hypothesis's documented hook for wrapping the body
    # that runs once per example.
    @functools.wraps(inner)
    def counted(*args: Any, **kwargs: Any) -> Any:
        __tracebackhide__ = True  # failures show the check, not this wrapper
        nonlocal count
        count += 1
        return inner(*args, **kwargs)

    handle.inner_test = counted
    try:
        return (yield)
    finally:
        handle.inner_test = inner
        item.user_properties.append((EXAMPLES, count))
