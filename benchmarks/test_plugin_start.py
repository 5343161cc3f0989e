"""Development benchmarks (not shipped): what the plugin adds to pytest's start in a host.

Run with ``pytest benchmarks/test_plugin_start.py --benchmark-enable -n0``. The wheel is built and
installed into a fresh venv, as a user gets it; the host is a repository with one test and no
arm configured, the run every repository where the wheel is installed pays for. Each round is a
whole ``python -m pytest`` process with the plugin loaded or blocked
(``-p no:arm_kinematics_gate``); the floor is that loading it adds under 50 ms to the median.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from pytest_benchmark.fixture import BenchmarkFixture

from tests.user_repos import Installed, build_wheel, install

FLOOR_S = 0.050
ROUNDS = 25


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Installed:
    work = tmp_path_factory.mktemp("plugin-start")
    return install([build_wheel(work)], work / "venv")


@pytest.fixture(scope="module")
def host(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A repository with one test, a pyproject.toml and no arm."""
    root = tmp_path_factory.mktemp("host")
    (root / "pyproject.toml").write_text('[project]\nname = "lab"\n', encoding="utf-8")
    test = "def test_lab():\n    assert sorted([3, 1, 2]) == [1, 2, 3]\n"
    (root / "test_lab.py").write_text(test, encoding="utf-8")
    return root


@pytest.fixture(scope="module")
def medians() -> dict[str, float]:
    """Median start time per plugin state, filled by the benchmarks in order (off, then on)."""
    return {}


@pytest.mark.parametrize("plugin", ["off", "on"])
def test_pytest_start_in_a_host_with_no_arm(
    benchmark: BenchmarkFixture,
    installed: Installed,
    host: Path,
    plugin: str,
    medians: dict[str, float],
) -> None:
    """One pytest run of the host; with the plugin it is under 50 ms slower (medians)."""
    blocked = ["-p", "no:arm_kinematics_gate"] if plugin == "off" else []
    command = ["python", "-m", "pytest", "-q", "-p", "no:cacheprovider", *blocked]

    def start() -> subprocess.CompletedProcess[str]:
        return installed.run(command, host)

    benchmark.group = "pytest start, no arm configured"
    run = benchmark.pedantic(start, rounds=ROUNDS, warmup_rounds=1)
    assert run.returncode == 0, run.stdout + run.stderr
    if benchmark.stats is None:
        pytest.skip("timing is disabled (run with --benchmark-enable -n0)")
    medians[plugin] = benchmark.stats.stats.median
    if plugin == "on":
        if "off" not in medians:
            pytest.skip("the run without the plugin was deselected: nothing to compare with")
        added = medians["on"] - medians["off"]
        benchmark.extra_info["added_ms"] = round(added * 1e3, 1)
        assert added < FLOOR_S, f"the plugin adds {added * 1e3:.1f} ms (floor 50 ms)"
