"""What a benchmark records in ``benchmark.extra_info``, shared by the writer and the reader.

The benchmarks in :mod:`arm_kinematics_gate.bench.suite` call :func:`ik_extra_info` /
:func:`fk_extra_info`; the report reads the same keys back from pytest-benchmark's JSON, so
the two cannot drift apart.
"""

from __future__ import annotations

from collections.abc import Sequence
from enum import StrEnum
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from arm_kinematics_gate.ik.result import IKResult


class Group(StrEnum):
    """The fixed benchmark groups (pytest-benchmark's ``group``), in report order.

    Each task target has a group of its own before them (:func:`target_group`).
    """

    IK_SAMPLED = "ik-sampled"
    IK_BATCH = "ik-batch"
    IK_TOLERANCE = "ik-tolerance"
    IK_GROWTH = "ik-growth"
    FK = "fk"


TARGET_GROUP_PREFIX = "ik-target-"


def target_group(target: str) -> str:
    """The group of the benchmarks at one named task target: ``ik-target-<name>``."""
    return TARGET_GROUP_PREFIX + target


def target_of(group: str) -> str | None:
    """The task target a group times, or None for a fixed group."""
    prefixed = group.startswith(TARGET_GROUP_PREFIX)
    return group.removeprefix(TARGET_GROUP_PREFIX) if prefixed else None


def group_title(group: str) -> str:
    """The heading of a group in the report and the chart."""
    if (target := target_of(group)) is not None:
        return f"IK at the task target {target!r} from the zero seed"
    return GROUP_TITLES.get(group, group)


# Every group holds a row of this name, the ikpy measurement the group's speed-ups divide:
# position-only IK in the IK groups, ikpy's FK in the FK group.
REFERENCE_ROW = "ikpy"
# MuJoCo's FK of one configuration: the cross-machine control (compiled C under a thin adapter).
CONTROL_GROUP = Group.FK
CONTROL_ROW = "mujoco"

# The field's numeric solvers the report measures ours against (their pose rows add "-pose").
NUMERIC_PEERS = ("pinocchio", "mink")
POSE_SUFFIX = "-pose"

# Closed-form pose IK: our analytic solver and the bare EAIK call it wraps. Their rows solve
# pose targets (no "-pose" suffix: they take nothing else); a set's batched rows (one call
# for the whole set, reported per pose) add "-batched". They are not numeric peers: the
# "faster than every numeric peer" floors never compare ours with them.
ANALYTIC_ROW = "analytic"
EAIK_ROW = "eaik"
CLOSED_FORM = (ANALYTIC_ROW, EAIK_ROW)
BATCHED_SUFFIX = "-batched"


def is_closed_form(series: str) -> bool:
    """Whether a series is a closed-form one (analytic, the bare EAIK call; batched or not)."""
    return series.removesuffix(BATCHED_SUFFIX) in CLOSED_FORM


def is_pose_row(row: str, series: str) -> bool:
    """Whether a row solves pose targets: a ``-pose`` row, or a closed-form one."""
    return row.endswith(POSE_SUFFIX) or is_closed_form(series)


GROUP_TITLES: dict[str, str] = {
    Group.IK_SAMPLED: "IK over a fixed set of FK-sampled targets from the zero seed",
    Group.IK_BATCH: (
        "Throughput: IK over a batch of FK-sampled targets from the zero seed (position targets;"
        " the closed-form rows: the same configurations' poses)"
    ),
    Group.IK_TOLERANCE: "IK over the FK-sampled position targets at each tolerance",
    Group.IK_GROWTH: "Pose IK over batches of FK-sampled poses of each size from the zero seed",
    Group.FK: "Forward kinematics",
}


def tolerance_row(series: str, tolerance: float) -> str:
    """The row of a solver at one tolerance in the tolerance group, e.g. ``ours @ 1e-09 m``."""
    return f"{series} @ {tolerance:.0e} m"


def size_row(series: str, size: int) -> str:
    """The row of a solver at one size in the batch-size group, e.g. ``eaik-batched @ 1,000``."""
    return f"{series} @ {size:,}"


def ik_extra_info(
    row: str, results: Sequence[IKResult], *, series: str | None = None
) -> dict[str, Any]:
    """``extra_info`` of an IK benchmark whose call solved ``results`` (one per target).

    Args:
        row: the row's name in the report (solver name, ``-pose`` for pose targets).
        results: the results of one benchmarked call, already judged by MuJoCo FK.
        series: the solver a row of the tolerance group belongs to (default: ``row``).

    Returns:
        JSON-ready values: worst and median position error [m], worst orientation error
        [rad] (pose targets) or None, solved count, target count, the tolerance [m], the
        arm's joint count, the row's series and the mean iteration count (kept in the JSON
        for tools; the Markdown report leaves it out).
    """
    errors = np.array([r.position_error for r in results])
    angles = [r.orientation_error for r in results if r.orientation_error is not None]
    return {
        "row": row,
        "unit": "target" if len(results) > 1 else "solve",
        "units": len(results),
        "error_m": float(errors.max()),
        "median_error_m": float(np.median(errors)),
        "orientation_error_rad": float(max(angles)) if angles else None,
        "solved": sum(r.converged for r in results),
        "tolerance_m": results[0].tolerance,
        "joints": len(results[0].q),
        "series": row if series is None else series,
        "iterations": float(np.mean([r.iterations for r in results])),
    }


def fk_extra_info(row: str, configurations: int, error_m: float | None) -> dict[str, Any]:
    """``extra_info`` of an FK benchmark.

    Args:
        row: the FK back end's name in the report.
        configurations: configurations evaluated by one benchmarked call.
        error_m: largest position disagreement with MuJoCo's FK [m], None for MuJoCo itself.
    """
    return {
        "row": row,
        "unit": "configuration",
        "units": configurations,
        "error_m": error_m,
        **dict.fromkeys(
            ("median_error_m", "orientation_error_rad", "solved", "tolerance_m", "iterations")
        ),
    }
