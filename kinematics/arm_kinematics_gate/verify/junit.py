"""Read the JUnit XML that pytest writes (``--junitxml``): each check, its outcome and figures.

This is the channel from the test suite to the report: tests record their measured figures
with pytest's ``record_property`` and the suite's conftest adds each test's docstring and its
hypothesis example count, so the report shows what the suite measured without recomputing it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path

from arm_kinematics_gate.errors import SuiteRunError

# Property names the suite's conftest records for every test (see conftest.py).
DESCRIPTION = "description"
EXAMPLES = "hypothesis_examples"

# Properties the trajectory (jump) checks record with the joint values along a path: a JSON list
# of waypoints, each the n joint values [rad or m]. The report plots the task path's when there
# is one, else the worst segment of the jump region's.
JUMP_PATH_PROPERTY = "jump_path_q"
REGION_PATH_PROPERTY = "jump_region_worst_path_q"

# What a check records a figure with: ``record_figure(name, value)`` (the checks' fixture).
RecordFigure = Callable[[str, object], None]


class Outcome(StrEnum):
    """Outcome of one check, as pytest reports it."""

    PASSED = "passed"
    FAILED = "failed"
    ERROR = "error"
    SKIPPED = "skipped"


@dataclass(frozen=True)
class Check:
    """One test case of the run.

    Attributes:
        module: dotted module of the test, e.g. ``tests.test_fk_agreement``.
        name: test name with its parameter id, e.g. ``test_x[ur5e:attachment_site]``.
        outcome: passed, failed, error (outside the test body) or skipped.
        duration_s: time pytest spent on the test (setup, call, teardown) [s].
        properties: ``record_property`` name/value pairs, in the order recorded.
        message: pytest's one-line failure, error or skip message ("" when passed).
        details: the failure text or traceback ("" when passed).
    """

    module: str
    name: str
    outcome: Outcome
    duration_s: float
    properties: tuple[tuple[str, str], ...] = ()
    message: str = ""
    details: str = ""

    @property
    def file(self) -> str:
        """The test file, e.g. ``tests/test_fk_agreement.py``."""
        return self.module.replace(".", "/") + ".py"

    @property
    def nodeid(self) -> str:
        """The pytest id of the test, e.g. ``tests/test_x.py::test_y[param]``."""
        return f"{self.file}::{self.name}"

    @property
    def description(self) -> str:
        """The test's one-line docstring, or "" when the suite did not record it."""
        return self.get(DESCRIPTION) or ""

    @property
    def examples(self) -> int | None:
        """Number of hypothesis examples the test ran, or None for a plain test."""
        value = self.get(EXAMPLES)
        return None if value is None else int(value)

    @property
    def figures(self) -> tuple[tuple[str, str], ...]:
        """The measured figures: every property but the description, example count and paths."""
        not_figures = (DESCRIPTION, EXAMPLES, JUMP_PATH_PROPERTY, REGION_PATH_PROPERTY)
        return tuple((k, v) for k, v in self.properties if k not in not_figures)

    def get(self, name: str) -> str | None:
        """The last value recorded for property ``name``, or None."""
        return next((v for k, v in reversed(self.properties) if k == name), None)


@dataclass(frozen=True)
class SuiteResult:
    """All checks of one pytest run.

    Attributes:
        checks: the test cases, in the order pytest ran them.
        time_s: duration of the whole run as pytest measured it [s].
    """

    checks: tuple[Check, ...]
    time_s: float

    def count(self, outcome: Outcome) -> int:
        """Number of checks with that outcome."""
        return sum(c.outcome is outcome for c in self.checks)

    @property
    def failed(self) -> tuple[Check, ...]:
        """Checks that failed or errored."""
        return tuple(c for c in self.checks if c.outcome in (Outcome.FAILED, Outcome.ERROR))


def parse_junit(path: str | Path) -> SuiteResult:
    """Read a JUnit XML file written by pytest.

    Raises:
        SuiteRunError: the file is missing or not pytest's JUnit XML.
    """
    p = Path(path)
    try:
        root = ET.parse(p).getroot()
    except (OSError, ET.ParseError) as exc:
        raise SuiteRunError(f"cannot read pytest's JUnit report {str(p)!r} ({exc})") from None
    suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
    if not suites:
        raise SuiteRunError(f"{str(p)!r} holds no <testsuite>: not pytest's JUnit report")
    checks = tuple(_check(case) for suite in suites for case in suite.iter("testcase"))
    return SuiteResult(checks=checks, time_s=sum(float(s.get("time", 0)) for s in suites))


def _check(case: ET.Element) -> Check:
    properties = tuple(
        (prop.get("name", ""), prop.get("value", "")) for prop in case.iter("property")
    )
    outcome, message, details = Outcome.PASSED, "", ""
    # An error (setup or teardown) outranks a failure, which outranks a skip.
    for tag, kind in (("error", Outcome.ERROR), ("failure", Outcome.FAILED)):
        element = case.find(tag)
        if element is not None:
            outcome, message, details = kind, element.get("message", ""), element.text or ""
            break
    else:
        skipped = case.find("skipped")
        if skipped is not None:
            outcome, message = Outcome.SKIPPED, skipped.get("message", "")
    return Check(
        module=case.get("classname", ""),
        name=case.get("name", ""),
        outcome=outcome,
        duration_s=float(case.get("time", 0)),
        properties=properties,
        message=message,
        details=details,
    )
