"""One arm's verdict as JSON beside its report, and the merge of many arms' into one summary.

``kinematics verify`` writes ``verify-<stem>.json`` next to ``verify-<stem>.md``: the arm, the
verdict, the counts, every figure the checks recorded and the report's file name. ``kinematics
verify --merge DIR...`` reads every such file under the folders given (one CI job per arm, say,
each uploading its reports) and writes one Markdown table, arm by arm: verdict, counts, the
headline figures and a link to each report. The figures are the runs' own values, copied.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from arm_kinematics_gate.errors import SuiteRunError
from arm_kinematics_gate.verify.junit import Outcome
from arm_kinematics_gate.verify.report import VerifyRun, figure_text

SUMMARY_VERSION = 1
# The figures the merged table shows per arm, if the arm's run recorded them.
HEADLINES = (
    ("fk_worst_position_m", "FK worst [m]"),
    ("ikpy_worst_position_m", "ikpy worst [m]"),
    ("analytic_found_rate", "analytic found"),
    ("jump_worst_step_deg", "jump worst [deg]"),
    ("jump_step_bound_deg", "jump bound [deg]"),
)


def run_summary(run: VerifyRun, arm: str, report: str) -> dict[str, Any]:
    """The JSON summary of one run.

    Args:
        run: the finished verification.
        arm: the arm's name.
        report: the Markdown report's file name (beside the summary).
    """
    result = run.suite.result
    return {
        "format": SUMMARY_VERSION,
        "arm": arm,
        "mjcf": str(run.mjcf),
        "spec": str(run.spec_path),
        "verdict": "PASSED" if run.status == 0 else "FAILED",
        "status": run.status,
        "counts": {o.value: result.count(o) for o in Outcome},
        "profile": run.options.profile.value,
        "pytest": run.suite.summary,
        "report": report,
        "figures": [
            {"check": check.name, "name": name, "value": value}
            for check in result.checks
            for name, value in check.figures
        ],
    }


def read_summaries(folders: list[Path]) -> list[tuple[Path, dict[str, Any]]]:
    """Every ``verify-*.json`` under the folders (searched recursively), with its path.

    Raises:
        SuiteRunError: a folder is missing, holds no summary, or a file is not one.
    """
    found = []
    for folder in folders:
        paths = sorted(folder.rglob("verify-*.json")) if folder.is_dir() else []
        if not paths:
            raise SuiteRunError(f"no verify-*.json under {str(folder)!r}: run kinematics verify")
        for path in paths:
            try:
                doc = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
                raise SuiteRunError(f"{str(path)!r} is no verify summary ({exc})") from None
            if not (isinstance(doc, dict) and doc.get("format") == SUMMARY_VERSION):
                raise SuiteRunError(f"{str(path)!r} is no verify summary (format 1)")
            found.append((path, doc))
    return found


def render_merged(summaries: list[tuple[Path, dict[str, Any]]], at: Path) -> str:
    """The merged Markdown summary, its links relative to the folder ``at`` it is written to."""
    failed = sum(doc["status"] != 0 for _, doc in summaries)
    verdict = "FAILED" if failed else "PASSED"
    lines = [
        "# Kinematics verification: every arm",
        "",
        f"**{verdict}**: {len(summaries) - failed} of {len(summaries)} arm(s) passed.",
        "",
        "| arm | verdict | passed | failed | errors | skipped | "
        + " | ".join(title for _, title in HEADLINES)
        + " | report |",
        "|---|---|---|---|---|---|" + "---|" * len(HEADLINES) + "---|",
    ]
    for path, doc in sorted(summaries, key=lambda item: item[1]["arm"]):
        counts = doc["counts"]
        figures = {f["name"]: f["value"] for f in doc["figures"]}
        link = Path(os.path.relpath(path.parent / doc["report"], at)).as_posix()
        cells = [
            f"`{doc['arm']}` ({Path(doc['mjcf']).name})",
            f"**{doc['verdict']}**" if doc["status"] else doc["verdict"],
            *(str(counts[o.value]) for o in Outcome),
            *(figure_text(figures[name]) if name in figures else "" for name, _ in HEADLINES),
            f"[{doc['report']}]({link})",
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
