"""The Markdown report of a verification run: verdict, failures, figures, plots, every check.

Everything in it comes from the pytest run (its JUnit XML: outcomes, failure texts, the
figures checks record with ``record_figure``) or from the arm's extracted spec; nothing is
measured here. When the arm's benchmark report (``benchmark-<arm>.md``, written by
``kinematics bench``) sits in the output folder, its content is included as a section of its
own.
"""

from __future__ import annotations

import platform
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

from arm_kinematics_gate.bench.machine import installed_version
from arm_kinematics_gate.checks.profiles import Profile
from arm_kinematics_gate.model.types import KinematicSpec
from arm_kinematics_gate.status import ExitStatus
from arm_kinematics_gate.verify.junit import Check, Outcome
from arm_kinematics_gate.verify.suite import SuiteOptions, SuiteRun

# Failure texts longer than this keep only their end, where pytest puts the assertion and
# hypothesis its falsifying example (pytest prints them in full).
MAX_DETAIL_LINES = 60

_RESULT = {
    Outcome.PASSED: "pass",
    Outcome.FAILED: "**FAIL**",
    Outcome.ERROR: "**ERROR**",
    Outcome.SKIPPED: "skip",
}


@dataclass(frozen=True)
class VerifyRun:
    """What one ``kinematics verify`` run established.

    Attributes:
        mjcf: the MJCF file checked.
        spec: the kinematic spec extracted from it.
        spec_path: the spec file the gate compared it with.
        spec_extracted: True when no spec was given and ``spec_path`` was extracted by this
            run (the gate then only confirms the extraction round trip).
        task: what the arm's task table holds (e.g. ``models/arm.task.toml: 2 targets``), or
            why there is none.
        options: hypothesis profile, workers and selection of the run.
        suite: the pytest run and its checks.
        reproduce: the command that repeats the run.
    """

    mjcf: Path
    spec: KinematicSpec
    spec_path: Path
    spec_extracted: bool
    task: str
    options: SuiteOptions
    suite: SuiteRun
    reproduce: str

    @property
    def status(self) -> int:
        """0 when every check passed (skips allowed), 1 when any failed or pytest said so."""
        failed = self.suite.status != 0 or bool(self.suite.result.failed)
        return ExitStatus.FAILED if failed else ExitStatus.OK


@dataclass(frozen=True)
class Plot:
    """A PNG written beside the report.

    Attributes:
        file: file name, relative to the report.
        caption: what it shows.
    """

    file: str
    caption: str


def render_verify_report(
    run: VerifyRun, plots: Sequence[Plot] = (), benchmark: str | None = None
) -> str:
    """The report as Markdown.

    Args:
        run: the verification run.
        plots: PNGs written beside the report, in display order.
        benchmark: the arm's benchmark report (Markdown) to include, or None.
    """
    result = run.suite.result
    # By test id: the same order for one process and for xdist's completion order.
    checks = sorted(result.checks, key=lambda c: (c.file, c.name))
    lines = _head(run)
    failed = [c for c in checks if c in result.failed]
    if failed:
        lines += ["", "## Failed checks"]
        for check in failed:
            lines += ["", *_failure(check)]
    lines += ["", "## Figures", "", *_figures(checks, run.options.profile)]
    if plots:
        lines += ["", "## Plots"]
        for plot in plots:
            lines += ["", f"![{plot.caption}]({plot.file})", "", f"*{plot.caption}*"]
    if benchmark is not None:
        source = (
            "From this folder's benchmark report (written by `kinematics bench`, not by this run):"
        )
        # The benchmark file's own "# ..." headings nest below this report's "## Benchmark".
        demoted = [f"##{line}" if line.startswith("#") else line for line in benchmark.splitlines()]
        lines += ["", "## Benchmark", "", source, "", *demoted]
    lines += ["", "## All checks"]
    for file in dict.fromkeys(c.file for c in checks):
        lines += ["", *_check_table(file, [c for c in checks if c.file == file])]
    return "\n".join(lines) + "\n"


def _head(run: VerifyRun) -> list[str]:
    """The title, the verdict with the counts, the summary table and how to reproduce."""
    result = run.suite.result
    verdict = "PASSED" if run.status == ExitStatus.OK else "FAILED"
    # In Outcome's order, each as the report words it ("errors", not "error").
    counts = ", ".join(
        f"{result.count(o)} {'errors' if o is Outcome.ERROR else o.value}" for o in Outcome
    )
    title = f"# Kinematics verification: `{run.mjcf.name}`"
    if run.spec_extracted:
        # In the first line: whoever reads only the title must not take the gate for proven.
        title += " (extracted spec: the gate only proved the extraction round trip)"
    lines = [
        title,
        "",
        f"**{verdict}**: {counts}; exit status {run.status}.",
        "",
        *_summary_table(run),
        "",
        f"Reproduce: `{run.reproduce}`",
    ]
    if run.spec_extracted:
        lines += [
            "",
            f"`--extract-spec`: the spec was extracted from this MJCF to `{run.spec_path}` and "
            "the gate ran against it, so the gate only confirms the extraction round trip. "
            "Review that file, commit it beside the MJCF (`kinematics init` does both) and "
            "verify against it to gate later edits.",
        ]
    return lines


def read_benchmark(path: Path) -> str | None:
    """The benchmark report at ``path``, or None when there is none."""
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return None


def _summary_table(run: VerifyRun) -> list[str]:
    spec = run.spec
    reviewed = "extracted by this run" if run.spec_extracted else "reviewed spec"
    options = run.options
    workers = "one process" if options.workers is None else f"pytest-xdist `-n {options.workers}`"
    selection = (
        "every shipped check"
        if options.select is None
        else f"only the checks matching `-k {options.select}`, not every check"
    )
    versions = ", ".join(
        f"{name} {installed_version(name)}" for name in ("mujoco", "ikpy", "numpy")
    )
    when = datetime.now(UTC).isoformat(timespec="seconds")
    rows = {
        "MJCF": f"`{run.mjcf}`, model `{spec.model}`",
        "end effector": f"{spec.end_effector_kind} `{spec.end_effector}`",
        "chain": f"{spec.n_joints} joints: {', '.join(f'`{n}`' for n in spec.joint_names)}",
        "gated against": f"`{run.spec_path}` ({reviewed})",
        "task table": run.task,
        "checks": selection,
        "hypothesis profile": f"`{options.profile.value}`",
        "workers": workers,
        "pytest": f"{run.suite.summary} (exit status {run.suite.status})",
        "run": f"{when}, Python {platform.python_version()}, {versions}",
    }
    return ["| | |", "|---|---|", *(f"| {k} | {_cell(v)} |" for k, v in rows.items())]


def _failure(check: Check) -> list[str]:
    details = (check.details or check.message).rstrip().splitlines()
    cut = len(details) - MAX_DETAIL_LINES
    if cut > 0:
        details = [f"... {cut} lines cut: run pytest for all", *details[cut:]]
    head = [f"### `{check.nodeid}` ({check.outcome.value})"]
    if check.description:
        head += ["", check.description]
    return [*head, "", "```text", *details, "```"]


def _figures(checks: Sequence[Check], profile: Profile) -> list[str]:
    rows = [
        f"| `{name}` | {figure_text(value)} | `{check.name}` |"
        for check in checks
        for name, value in check.figures
    ]
    property_tests = [c for c in checks if c.examples is not None]
    examples = sum(c.examples or 0 for c in property_tests)
    tally = (
        f"Hypothesis ran {examples} examples in {len(property_tests)} property-based checks "
        f"(profile `{profile.value}`)."
    )
    if not rows:
        return ["No check recorded a figure.", "", tally]
    return ["| figure | value | check |", "|---|---|---|", *rows, "", tally]


def _check_table(file: str, checks: Sequence[Check]) -> list[str]:
    tally = ", ".join(
        f"{n} {o.value}" for o in Outcome if (n := sum(c.outcome is o for c in checks))
    )
    rows = []
    for c in checks:
        text = f"`{c.name}`" + (f": {c.description}" if c.description else "")
        if c.outcome is not Outcome.PASSED and c.message:
            text += f"<br>{c.message.splitlines()[0]}"
        figures = [f"{c.examples} examples"] if c.examples is not None else []
        figures += [f"{k} = {figure_text(v)}" for k, v in c.figures]
        rows.append(
            f"| {_RESULT[c.outcome]} | {_cell(text)} | {_cell('; '.join(figures))} "
            f"| {c.duration_s:.2f} |"
        )
    return [
        f"### `{file}`: {tally}",
        "",
        "| result | check | figures | time [s] |",
        "|---|---|---|---|",
        *rows,
    ]


def figure_text(text: str) -> str:
    """A recorded figure as reports show it: numbers to 4 significant digits, other text as is."""
    try:
        number = float(text)
    except ValueError:
        return _cell(text)
    return text if text.lstrip("-").isdigit() else f"{number:.4g}"


def _cell(text: str) -> str:
    # One table row per check: no line breaks or column separators inside a cell.
    return " ".join(text.split()).replace("|", "\\|")
