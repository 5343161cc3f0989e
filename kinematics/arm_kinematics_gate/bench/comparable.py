"""What makes two benchmark runs comparable, and the warnings when they are less so.

A run records its machine (:mod:`arm_kinematics_gate.bench.machine`) and, next to every row,
the reference workload's times. ``bench compare`` warns when the runs differ in a library
version or in Python or BLAS (then a change may be theirs, not the code's), when a run ran
on a busy machine (load above half the cores at its start or end) or its reference kernels
spread widely (their IQR over the run above :data:`NOISY_SPREAD` of their median), and when
a run kept no rounds or no reference (a run saved before they were recorded).
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np

from arm_kinematics_gate.bench.results import BenchRun

# A reference kernel whose times over the run spread more than this (IQR / median) ran on a
# machine too busy for a few percent to mean anything.
NOISY_SPREAD = 0.10
# Load per core (1-minute average) above which other work competed with the benchmarks.
BUSY_LOAD_PER_CORE = 0.5
# The versions a change may be due to.
_PACKAGES = ("numpy", "scipy", "ikpy", "mujoco", "pin", "mink", "daqp")


def kernel_times(run: BenchRun) -> dict[str, list[float]]:
    """Every time of each reference kernel over the run [s]."""
    times: dict[str, list[float]] = defaultdict(list)
    for row in run.rows:
        for kernel, values in row.reference.items():
            times[kernel].extend(values)
    return dict(times)


def kernel_medians(run: BenchRun) -> dict[str, float]:
    """Each reference kernel's median time over the run [s] (empty without the reference)."""
    return {k: float(np.median(v)) for k, v in kernel_times(run).items()}


def reference_spread(run: BenchRun) -> float | None:
    """The widest relative spread of a reference kernel over the run (IQR / median), or None."""
    spreads = [
        float(np.subtract(*np.percentile(v, [75, 25])) / np.median(v))
        for v in kernel_times(run).values()
    ]
    return max(spreads) if spreads else None


def describe_run(run: BenchRun) -> str:
    """One line: the run, its machine and versions, its load and its reference's spread."""
    m = run.machine
    versions = ", ".join(f"{p} {m.version(p)}" for p in ("numpy", "ikpy", "mujoco", "scipy"))
    cores = f"{'?' if m.cores is None else m.cores} cores"
    if m.cpus is not None:
        cores += f" (run on CPU {', '.join(map(str, m.cpus))})"
    spread = reference_spread(run)
    return (
        f"{run.source} ({run.datetime}, commit {run.commit}): {m.cpu}, {cores}, "
        f"frequency {m.frequency}, {m.python}, BLAS {m.blas}, {versions}, "
        f"load at start {_load(m.load_average)}, at end {_load(m.load_average_after)}, "
        f"reference spread {'?' if spread is None else f'{100 * spread:.1f} %'}"
    )


def comparability_warnings(a: BenchRun, b: BenchRun) -> list[str]:
    """What makes the runs less comparable, one sentence each (empty when nothing does)."""
    ma, mb = a.machine, b.machine
    differ = [
        f"{name} {va} vs {vb}"
        for name, va, vb in [
            ("Python", ma.python, mb.python),
            ("BLAS", ma.blas, mb.blas),
            *((p, ma.version(p), mb.version(p)) for p in _PACKAGES),
        ]
        if va != vb
    ]
    versions = f"A and B differ in {', '.join(differ)}: a change may be theirs, not the code's"
    return ([versions] if differ else []) + _run_warnings("A", a) + _run_warnings("B", b)


def _run_warnings(name: str, run: BenchRun) -> list[str]:
    """A run's own warnings: busy, noisy, or missing what the verdict is drawn from."""
    warnings = []
    m = run.machine
    loads = [x for x in (m.load_average, m.load_average_after) if x is not None]
    if m.cores and loads and max(loads) > BUSY_LOAD_PER_CORE * m.cores:
        warnings.append(
            f"{name} ran on a busy machine (load {_load(m.load_average)} at start, "
            f"{_load(m.load_average_after)} at end, {m.cores} cores): CPU time and the "
            "reference next to each row cancel most of it, not the caches and memory it shares"
        )
    spread = reference_spread(run)
    if spread is not None and spread > NOISY_SPREAD:
        warnings.append(
            f"{name}'s reference kernels spread {100 * spread:.1f} % (IQR / median) over the "
            f"run, more than {100 * NOISY_SPREAD:g} %: a noisy run"
        )
    if not any(row.reference for row in run.rows):
        warnings.append(
            f"{name} has no reference workload next to its rows (an older run): its figures "
            "are over its MuJoCo FK median"
        )
    if not any(row.data for row in run.rows):
        warnings.append(
            f"{name} kept no rounds (saved without --benchmark-save-data): its changes have no "
            "interval and are judged on the medians alone"
        )
    return warnings


def _load(value: float | None) -> str:
    """A load average, or "?" when not recorded."""
    return "?" if value is None else f"{value:.2f}"
