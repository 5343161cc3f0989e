"""Synthetic pytest-benchmark JSON runs for the report and compare tests (no timing involved)."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
from pytest_benchmark.utils import get_machine_id

from arm_kinematics_gate.bench.machine import MACHINE_KEY
from arm_kinematics_gate.bench.passes import merge_passes
from arm_kinematics_gate.bench.reference import Kernel
from arm_kinematics_gate.bench.results import REFERENCE_KEY, RUN_KEY, SKIPPED_KEY

# key "group/row" -> (median seconds per benchmarked call, units per call, solved or None)
Rows = dict[str, tuple[float, int, int | None]]

# The folder pytest-benchmark saves this machine's runs in (e.g. Linux-CPython-3.11-64bit).
MACHINE = get_machine_id()

# A run shaped like the real suite's: 50-target rounds, a 1,000-configuration batch.
TYPICAL: Rows = {
    "ik-target-pick/ikpy": (25e-3, 1, 1),
    "ik-target-pick/dls-mujoco": (0.4e-3, 1, 1),
    "ik-target-pick/ours": (0.25e-3, 1, 1),
    "ik-sampled/ikpy": (1.0, 50, 48),
    "ik-sampled/ours": (10e-3, 50, 50),
    "ik-sampled/ours-pose": (50e-3, 50, 50),
    "fk/ikpy": (30e-6, 1, None),
    "fk/mujoco": (5e-6, 1, None),
    "fk/hand-batched": (1.5e-3, 1000, None),
}


# The same with the peers' rows and the tolerance group (rows "<solver> @ <tolerance> m").
WITH_PEERS: Rows = {
    **TYPICAL,
    "ik-target-pick/pinocchio": (0.4e-3, 1, 1),
    "ik-target-pick/mink": (0.6e-3, 1, 1),
    "ik-sampled/pinocchio": (15e-3, 50, 50),
    "ik-sampled/mink": (30e-3, 50, 47),
    "ik-tolerance/ours @ 1e-06 m": (5e-3, 50, 50),
    "ik-tolerance/ours @ 1e-12 m": (8e-3, 50, 50),
    "ik-tolerance/pinocchio @ 1e-06 m": (10e-3, 50, 50),
    "ik-tolerance/pinocchio @ 1e-12 m": (20e-3, 50, 49),
}

# The same with the closed-form rows: analytic at PICK 25 us (1,200x ikpy-pose's 30 ms, 5x the
# bare eaik call's 5 us), and per sampled pose, per pose and batched.
WITH_ANALYTIC: Rows = {
    **WITH_PEERS,
    "ik-target-pick/ikpy-pose": (30e-3, 1, 1),
    "ik-target-pick/analytic": (25e-6, 1, 1),
    "ik-target-pick/eaik": (5e-6, 1, 1),
    "ik-sampled/analytic": (1e-3, 50, 50),
    "ik-sampled/analytic-batched": (0.5e-3, 50, 50),
    "ik-sampled/eaik": (0.25e-3, 50, 50),
}


# Each reference kernel's time next to every row [s]: a row's figure is its median over this.
REFERENCE_S = 250e-6


def spread_around(median: float, count: int, spread: float) -> list[float]:
    """``count`` times evenly spread over ``median * (1 +- spread)``, whose median is ``median``."""
    return [float(t) for t in median * (1 + spread * np.linspace(-1, 1, count))]


def synthetic_run(
    rows: Rows,
    *,
    cpu: str = "Test CPU 9000",
    cores: int = 8,
    skipped: tuple[tuple[str, str], ...] = (),
    recorded: bool = True,
    spread: float = 0.05,
    rounds: int = 30,
) -> dict[str, Any]:
    """A pytest-benchmark JSON document with the given medians and this suite's extra_info.

    Args:
        rows: the rows.
        cpu: the CPU named in the machine information.
        cores: its core count.
        skipped: (test id, reason) of benchmarks the run skipped.
        recorded: whether the run kept its rounds (30 a row) and the reference next to each
            row (20 times of each kernel, 2 % apart), as ``kinematics bench`` records them.
        spread: the rounds' spread around the median (0.05: 5 % either side; their 10th
            percentile, the time compare judges by, is then 0.96 times the median).
        rounds: how many rounds a recorded row kept.
    """
    benchmarks = []
    for key, (median, units, solved) in rows.items():
        group, row = key.split("/")
        series, _, tolerance = row.partition(" @ ")
        iqr = 0.1 * median
        benchmarks.append(
            {
                "group": group,
                "name": f"test_{row}",
                "fullname": f"benchmarks/test_{group}.py::test_{row}",
                "params": None,
                "param": None,
                "extra_info": {
                    "row": row,
                    "unit": "configuration" if solved is None else "target",
                    "units": units,
                    "error_m": 2e-10 if solved is not None else 1e-16,
                    "median_error_m": 1e-13 if solved is not None else None,
                    "orientation_error_rad": None,
                    "solved": solved,
                    "tolerance_m": (float(tolerance.removesuffix(" m")) if tolerance else 1e-9)
                    if solved is not None
                    else None,
                    "joints": 6 if solved is not None else None,
                    "series": series,
                    "iterations": 8.0 if solved is not None else None,
                }
                | (
                    {REFERENCE_KEY: {k.value: spread_around(REFERENCE_S, 20, 0.02) for k in Kernel}}
                    if recorded
                    else {}
                ),
                "options": {
                    "disable_gc": False,
                    "timer": "process_time",
                    "min_rounds": 30,
                    "max_time": 3.0,
                    "min_time": 0.001,
                    "warmup": 1,
                },
                "stats": {
                    "min": 0.9 * median,
                    "max": 1.5 * median,
                    "mean": median,
                    "stddev": iqr,
                    "rounds": 30,
                    "median": median,
                    "iqr": iqr,
                    "q1": median - iqr / 2,
                    "q3": median + iqr / 2,
                    "iqr_outliers": 0,
                    "stddev_outliers": 0,
                    "outliers": "0;0",
                    "ld15iqr": 0.9 * median,
                    "hd15iqr": 1.5 * median,
                    "ops": 1.0 / median,
                    "total": 30 * median,
                    "iterations": 1,
                }
                | ({"data": spread_around(median, rounds, spread)} if recorded else {}),
            }
        )
    versions = {"numpy": "2.4.6", "scipy": "1.17.1", "ikpy": "4.2.1", "mujoco": "4.0.1"}
    return {
        "machine_info": {
            "node": "test",
            "python_implementation": "CPython",
            "python_version": "3.11.7",
            "system": "Linux",
            "cpu": {"brand_raw": "from cpuinfo", "count": 2},
            MACHINE_KEY: {
                "cpu": cpu,
                "cores": cores,
                "cpus": [cores - 1],
                "python": "CPython 3.11.7",
                "system": "Linux test x86_64",
                "blas": "scipy-openblas 0.3.31",
                "versions": versions,
                "load_average": 0.25,
                "load_average_after": 0.5,
                "frequency": "governor performance, 3000 of 3000 MHz",
            },
        },
        "commit_info": {"id": "0123456789abcdef0123", "dirty": False},
        "benchmarks": benchmarks,
        "datetime": "2026-01-01T00:00:00+00:00",
        "version": "5.2.3",
        RUN_KEY: {SKIPPED_KEY: [{"test": test, "reason": reason} for test, reason in skipped]},
    }


def slowed(run: dict[str, Any], factor: float, *, only: str | None = None) -> dict[str, Any]:
    """A copy of a run with the medians (quartiles, rounds) of one row, or all rows, times factor.

    All rows slowed is a slower machine: the reference next to each row is slowed too.
    """
    doctored = copy.deepcopy(run)
    for bench in doctored["benchmarks"]:
        if only is None or f"{bench['group']}/{bench['extra_info']['row']}" == only:
            stats = bench["stats"]
            for field in ("median", "mean", "q1", "q3", "iqr", "min", "max"):
                stats[field] *= factor
            stats["ops"] /= factor
            if "data" in stats:
                stats["data"] = [t * factor for t in stats["data"]]
        if only is None:
            reference = bench["extra_info"].get(REFERENCE_KEY, {})
            for kernel, times in reference.items():
                reference[kernel] = [t * factor for t in times]
    return doctored


def save(storage: Path, stem: str, run: dict[str, Any], machine: str = MACHINE) -> Path:
    """Write a run where pytest-benchmark's file storage would keep it."""
    path = storage / machine / f"{stem}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(run), encoding="utf-8")
    return path


def in_passes(rows: Rows, factors: tuple[float, ...], **options: Any) -> dict[str, Any]:
    """A run of ``len(factors)`` passes, each pass a synthetic run with every row times its factor.

    The passes are merged as ``kinematics bench`` merges them (the reference is not slowed:
    each factor is a process that runs the code, and only the code, slower).
    """
    passes = [synthetic_run(rows, **options) for _ in factors]
    for document, factor in zip(passes, factors, strict=True):
        for bench in document["benchmarks"]:
            bench["stats"]["data"] = [t * factor for t in bench["stats"]["data"]]
    return merge_passes(passes)
