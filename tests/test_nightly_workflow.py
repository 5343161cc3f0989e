"""The shipped nightly workflow, its three jobs run as GitHub would, in a repository of two arms.

``examples/nightly.yml``: the ``arms`` job's matrix (``kinematics arms --json``), one ``verify``
job per matrix entry (its ``${{ matrix.arm.* }}`` filled in, each writing its own folder, as an
artifact would be), then the ``summary`` job's merge of those folders (downloaded artifacts).
Two things differ from GitHub, and say so: the install steps are skipped (the package is
installed), and ``PYTEST_ADDOPTS=-k spec_gate`` narrows the checks to the gate (the checks are
tested elsewhere; here it is the workflow's commands and how the jobs hand over).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from arm_kinematics_gate.cli.main import main
from tests.arms import CX4_MJCF, CX4_SPEC, OTHER_ARMS, ROOT

WORKFLOW = ROOT / "examples" / "nightly.yml"


def job_runs(workflow: str, job: str) -> list[str]:
    """The ``run:`` commands of one job, in order (the installs left out)."""
    body = workflow.split(f"\n  {job}:\n", 1)[1].split("\n\n  ", 1)[0]
    runs = re.findall(r"^ {8}run: (.+)$|^ {6}- run: (.+)$", body, re.M)
    return [a or b for a, b in runs if not (a or b).startswith("pip install")]


def bash(command: str, cwd: Path, **env: str) -> subprocess.CompletedProcess[str]:
    """One step in bash as GitHub runs it, with this test environment's kinematics on PATH."""
    path = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"
    variables = {**os.environ, "PATH": path, "PYTEST_ADDOPTS": "-k spec_gate", **env}
    variables = {k: v for k, v in variables.items() if not k.startswith("PYTEST_XDIST")}
    return subprocess.run(
        ["bash", "-eo", "pipefail", "-c", command],
        cwd=cwd,
        env=variables,
        capture_output=True,
        text=True,
        timeout=600,
    )


@pytest.mark.slow
def test_the_nightly_jobs_verify_each_arm_and_merge_their_reports(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """arms -> one verify per arm -> merge: one summary row per arm, each linking its report."""
    repo = tmp_path / "robot"
    (repo / "models").mkdir(parents=True)
    for path in (CX4_MJCF, CX4_SPEC):
        shutil.copy(path, repo / "models" / path.name)
    (repo / "pyproject.toml").write_text(
        f'[tool.kinematics]\nspecs = ["models/{CX4_SPEC.name}"]\n', encoding="utf-8"
    )
    shutil.copy(OTHER_ARMS[0].mjcf, repo / "models" / "ur5e.xml")
    monkeypatch.chdir(repo)
    assert main(["init", "models/ur5e.xml", "--ee", OTHER_ARMS[0].end_effector]) == 0
    workflow = WORKFLOW.read_text(encoding="utf-8")
    outputs = tmp_path / "github-output"
    (matrix_step,) = job_runs(workflow, "arms")
    assert bash(matrix_step, repo, GITHUB_OUTPUT=str(outputs)).returncode == 0
    matrix = json.loads(outputs.read_text().split("matrix=", 1)[1])
    assert [arm["name"] for arm in matrix] == ["cx4_a601c", "ur5e"]
    for arm in matrix:
        for step in job_runs(workflow, "verify"):
            filled = re.sub(r"\$\{\{ matrix\.arm\.(\w+) \}\}", lambda m, a=arm: a[m[1]], step)
            run = bash(filled, repo)
            assert run.returncode == 0, run.stdout + run.stderr
    # The artifacts, downloaded into reports/arms/<artifact name>/ as download-artifact does.
    for arm in matrix:
        shutil.copytree(
            repo / "reports" / arm["name"], repo / "reports/arms" / f"kinematics-{arm['name']}"
        )
    summary = tmp_path / "step-summary.md"
    for step in job_runs(workflow, "summary"):
        run = bash(step, repo, GITHUB_STEP_SUMMARY=str(summary))
        assert run.returncode == 0, run.stdout + run.stderr
    text = summary.read_text()
    assert "**PASSED**: 2 of 2 arm(s) passed." in text
    for arm in matrix:
        assert f"](arms/kinematics-{arm['name']}/verify-" in text
