"""The shipped GitHub Actions workflow, run as GitHub would on a pull request, in a git repository.

The ``run`` steps of ``examples/github-actions.yml`` run in order (all of them with ``--slow``;
else through the pull request's diff, the one step no other test runs), in bash as GitHub runs
them (``-eo pipefail``), their ``if:`` honoured (after a failure only ``always()`` steps run),
with the job's ``env``, ``GITHUB_STEP_SUMMARY`` and the pull request's base revision filled in.
The repository has a ``main`` branch and a pull request that moves the scene's upper arm 0.2 mm
and regenerates its spec. Two things differ from GitHub, and say so: the install step is this
test environment's (the package is installed already), and ``PYTEST_ADDOPTS=-k spec_gate``
narrows the checks ``pytest`` and ``kinematics verify`` run to the gate (the checks are tested
elsewhere; here it is the workflow's commands and their order).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests.arms import ROOT
from tests.git_repos import (
    GIT_ENV,
    SCENE_EE,
    SCENE_MJCF,
    SCENE_SPEC,
    commit,
    git,
    kinematics,
    write_scene,
)

WORKFLOW = ROOT / "examples" / "github-actions.yml"
# The expressions the workflow may use, and what they are on a pull request.
CONDITIONS = {"always()": True, "github.event_name == 'pull_request'": True}
BASE_SHA = "${{ github.event.pull_request.base.sha }}"


def step_fields(workflow: str) -> tuple[dict[str, str], list[dict[str, str]]]:
    """The job's ``env`` and each step's own one-line fields (``uses``, ``if``, ``run``)."""
    job = workflow.split("\n    steps:\n", 1)
    env = dict(re.findall(r"^      (\w+): (.+)$", job[0].split("\n    env:\n", 1)[1], re.M))
    steps = []
    for item in re.split(r"^      - ", job[1], flags=re.M)[1:]:
        lines = item.splitlines()
        own = [lines[0], *(line[8:] for line in lines[1:] if re.match(r"^ {8}\w", line))]
        steps.append(dict(line.split(": ", 1) for line in own if ": " in line))
    return env, steps


@pytest.fixture(scope="module")
def pull_request(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """A repository on a pull request's branch, and the hash of its base (``main``)."""
    repo = tmp_path_factory.mktemp("ci") / "robot"
    repo.mkdir()
    git(repo, "init", "-q", "-b", "main")
    write_scene(repo)
    assert kinematics(repo, "init", SCENE_MJCF, "--ee", SCENE_EE) == 0
    commit(repo, "Add the scene", "base")
    git(repo, "checkout", "-q", "-b", "pr")
    write_scene(repo, upper="0.3002")
    assert kinematics(repo, "init", SCENE_MJCF, "--ee", SCENE_EE, "--force") == 0
    commit(repo, "Lengthen the upper arm 0.2 mm", "head")
    return repo, git(repo, "rev-parse", "main").strip()


def run_steps(repo: Path, base: str, summary: Path, *, until_diff: bool) -> list[tuple[str, int]]:
    """Run the workflow's steps in order (all, or through the diff step); each command's status.

    A command is shown without its redirection into the summary.
    """
    job_env, steps = step_fields(WORKFLOW.read_text(encoding="utf-8"))
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTEST_")}
    env |= {**GIT_ENV, **job_env, "GITHUB_STEP_SUMMARY": str(summary)}
    env |= {"PATH": f"{Path(sys.executable).parent}{os.pathsep}{env['PATH']}"}
    env |= {"PYTEST_ADDOPTS": "-k spec_gate"}
    runs = [step for step in steps if "run" in step]
    assert runs[0]["run"].startswith("pip install arm-kinematics-gate")
    ran: list[tuple[str, int]] = []
    for step in runs[1:]:
        condition = step.get("if")
        if condition is not None and not CONDITIONS[condition]:
            continue
        if any(status for _, status in ran) and condition != "always()":
            continue  # as on GitHub: after a failure, only always() steps run
        command = step["run"].replace(BASE_SHA, base)
        assert "${{" not in command, command
        done = subprocess.run(
            ["bash", "-eo", "pipefail", "-c", command], cwd=repo, env=env, capture_output=True
        )
        ran.append((command.split(" >>")[0], done.returncode))
        if until_diff and BASE_SHA in step["run"]:
            break
    return ran


@pytest.mark.parametrize(
    "until_diff", [True, pytest.param(False, marks=pytest.mark.slow)], ids=["to-diff", "all"]
)
def test_on_a_pull_request_the_workflow_passes_and_writes_its_diff_to_the_job_summary(
    pull_request: tuple[Path, str], until_diff: bool
) -> None:
    """Each step passes, in order; the summary is the pull request's markdown diff."""
    repo, base = pull_request
    summary = repo.parent / f"summary-{until_diff}.md"
    ran = run_steps(repo, base, summary, until_diff=until_diff)
    diff = (f'kinematics diff --rev "{base}" --format markdown', 0)
    assert ran == ([diff] if until_diff else [diff, ("pytest", 0), ("kinematics verify", 0)])
    text = summary.read_text(encoding="utf-8")
    assert text.startswith(f"## Kinematics, `{base}` ({base[:10]}) -> the work tree\n")
    assert "| body 'upper' | translation | [0, 0, 0.3] -> [0, 0, 0.3002] | 0.0002 m |" in text
    assert f"**Reviewed**: `{SCENE_SPEC}` was regenerated with the change" in text
    assert until_diff or (repo / "reports" / "verify-scene.md").is_file()
