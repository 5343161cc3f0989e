"""A benchmark run made of several passes: child runs of the whole suite, merged into one run.

A row's rounds within one process agree more closely than the same row's rounds in two
processes: each process lays out its memory and hashes its strings differently (pyperf runs
20 processes for this reason), and the machine's own state drifts over minutes. Timing each row
in several passes, one process each, spread over the run, puts that spread into the run, where
``bench compare`` can see it (:mod:`arm_kinematics_gate.bench.compare` judges by the passes).

:func:`merge_passes` turns the passes' pytest-benchmark JSON documents into one document of
the same format: each row's rounds and reference times are the passes' in order, its
statistics are recomputed by pytest-benchmark's own :class:`~pytest_benchmark.stats.Stats`,
and :data:`PASS_ROUNDS_KEY` / :data:`PASS_REFERENCE_KEY` in its ``extra_info`` say how many of
them each pass contributed. A row timed in fewer passes (ikpy's single round over the
1,000-target batch is timed in the first alone) keeps the passes it has.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any

from pytest_benchmark.stats import Stats

from arm_kinematics_gate.bench.machine import MACHINE_KEY
from arm_kinematics_gate.bench.results import PASS_REFERENCE_KEY, PASS_ROUNDS_KEY, REFERENCE_KEY
from arm_kinematics_gate.errors import BenchmarkOptionError

# The machine information's key holding the number of passes.
PASSES_KEY = "passes"


def check_passes(passes: int) -> int:
    """Return a number of passes unchanged after checking it is a whole number >= 1.

    Raises:
        BenchmarkOptionError: anything else.
    """
    if isinstance(passes, bool) or not isinstance(passes, int) or passes < 1:
        raise BenchmarkOptionError("--passes", passes, "must be a whole number >= 1")
    return passes


def merge_passes(documents: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """One pytest-benchmark document from the documents of the passes of a run, in order.

    The run's own information (commit, date, skipped rows, machine and the load at its
    start) is the first pass's; the load after it is the last pass's.

    Args:
        documents: (passes,) pytest-benchmark JSON documents of the same suite and arm.

    Raises:
        ValueError: no documents.
    """
    if not documents:
        raise ValueError("a run has at least one pass")
    merged = copy.deepcopy(documents[0])
    rows: dict[str, list[dict[str, Any]]] = {}
    for bench in (bench for document in documents for bench in document["benchmarks"]):
        rows.setdefault(bench["fullname"], []).append(bench)
    merged["benchmarks"] = [_merge_row(passes) for passes in rows.values()]
    last = documents[-1]["machine_info"].get(MACHINE_KEY, {})
    ours = merged["machine_info"].setdefault(MACHINE_KEY, {})
    if "load_average_after" in last:
        ours["load_average_after"] = last["load_average_after"]
    ours[PASSES_KEY] = len(documents)
    return merged


def _merge_row(passes: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """One row from its benchmark in each pass that timed it."""
    row = copy.deepcopy(passes[0])
    stats = Stats()  # type: ignore[no-untyped-call]  # untyped upstream
    stats.data = [t for bench in passes for t in bench["stats"].get("data", ())]
    if stats:
        row["stats"] = {**stats.as_dict(), "data": stats.data}  # type: ignore[no-untyped-call]
        row["stats"]["iterations"] = passes[0]["stats"].get("iterations", 1)
    extra = row.setdefault("extra_info", {})
    extra[PASS_ROUNDS_KEY] = [len(b["stats"].get("data", ())) for b in passes]
    references = [(b.get("extra_info") or {}).get(REFERENCE_KEY) or {} for b in passes]
    if all(references):
        extra[REFERENCE_KEY] = {k: [t for r in references for t in r[k]] for k in references[0]}
        extra[PASS_REFERENCE_KEY] = [len(next(iter(r.values()))) for r in references]
    return row
