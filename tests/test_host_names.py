"""The package is a guest: a host repository's own ``kinematics`` module keeps working beside it.

Robot repositories often hold a module named ``kinematics``; the wheel installs only
``arm_kinematics_gate``. Through the wheel, in a fresh venv: a host with its own ``kinematics``
package, and one with a ``kinematics.py`` module, run their own tests and the arm checks in one
``pytest`` run (and one ``python -m pytest`` run, which puts the host first on ``sys.path``);
a distribution that installs a ``kinematics`` package lives beside ours without either
overwriting the other's files; and in a host with no arm configured the plugin imports nothing
beyond its own small start-up modules. The checks run in the dev profile and only a few of them
(``-k``): every check module is still imported, which is where names would clash.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from tests.arms import OTHER_ARMS
from tests.user_repos import Installed, install

UR5E = OTHER_ARMS[0]
# The host's own tests, one arm check that needs the gate and one that needs all three FKs.
SELECTION = "lab or spec_gate or three_ways"
PYTEST = ("-q", "-rA", "-p", "no:cacheprovider", "-k", SELECTION)

HOST_DH = '''
"""The lab's own kinematics helpers (a DH transform)."""
import math


def dh(a, alpha, d, theta):
    """Standard Denavit-Hartenberg transform as nested lists."""
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return [
        [ct, -st * ca, st * sa, a * ct],
        [st, ct * ca, -ct * sa, a * st],
        [0.0, sa, ca, d],
        [0.0, 0.0, 0.0, 1.0],
    ]
'''

HOST_TEST = """
from pathlib import Path

import kinematics
from kinematics import dh


def test_lab_dh_is_the_labs_own():
    assert Path(kinematics.__file__).resolve().is_relative_to(Path.cwd().resolve())
    assert dh(0.5, 0.0, 0.2, 0.0)[0][3] == 0.5
"""

# A stand-in for PyPI's `kinematics` (0.1.7 installs kinematics/__init__.py, attitude.py, ...).
THEIR_DISTRIBUTION = {
    "pyproject.toml": '[project]\nname = "kinematics"\nversion = "0.1.7"\n'
    '[tool.setuptools]\npackages = ["kinematics"]\n',
    "kinematics/__init__.py": '"""Someone else\'s kinematics library."""\n',
    "kinematics/attitude.py": "def identity():\n    return [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n",
}

THEIR_TEST = """
import kinematics.attitude


def test_lab_uses_the_installed_kinematics_library():
    assert kinematics.attitude.identity()[1][1] == 1
"""

# Writes the modules loaded by the time a test runs (stdlib and third party alike).
MODULES_TEST = """
import json, os, sys


def test_lab_records_its_modules():
    with open(os.environ["MODULES_OUT"], "w") as out:
        json.dump(sorted(sys.modules), out)
"""

# What the plugin may import in a host with no arm: pytest, the standard library and these.
START_MODULES = {
    "arm_kinematics_gate",
    "arm_kinematics_gate.checks",
    "arm_kinematics_gate.checks.plugin",
    "arm_kinematics_gate.table",
}

# Reads both distributions' RECORD: each file, and whether its bytes still have that hash.
RECORDS = """
import base64, hashlib, importlib.metadata as md, json
out = {}
for name in ("arm-kinematics-gate", "kinematics"):
    rows = []
    for f in md.files(name):
        ok = None
        if f.hash is not None:
            digest = hashlib.new(f.hash.mode, f.locate().read_bytes()).digest()
            ok = base64.urlsafe_b64encode(digest).rstrip(b"=").decode() == f.hash.value
        rows.append([str(f), ok])
    out[name] = rows
print(json.dumps(out))
"""


def write_files(root: Path, files: dict[str, str]) -> Path:
    """Write ``files`` (relative path -> text) under ``root``; returns ``root``."""
    for relative, text in files.items():
        path = root / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return root


def arm_host(root: Path, files: dict[str, str]) -> Path:
    """A host repository holding the UR5e MJCF (and its license) beside ``files``."""
    write_files(root, files)
    (root / "models").mkdir()
    shutil.copy(UR5E.mjcf, root / "models" / "ur5e.xml")
    shutil.copy(UR5E.mjcf.parent / "LICENSE", root / "models" / "LICENSE")
    return root


@dataclass(frozen=True)
class Hosts:
    """The venvs and the host repositories, each host's arm initialised.

    Attributes:
        ours: a venv holding our wheel alone.
        both: a venv holding our wheel and a distribution that installs ``kinematics``.
        arms: host name -> (its venv, its repository), ``kinematics init`` done.
        bare: a repository with no arm, whose test writes ``sys.modules`` to ``MODULES_OUT``.
    """

    ours: Installed
    both: Installed
    arms: dict[str, tuple[Installed, Path]]
    bare: Path


@pytest.fixture(scope="module")
def hosts(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Hosts:
    """The venvs and hosts, built once for the module."""
    work = tmp_path_factory.mktemp("hosts")
    ours = install([wheel], work / "venv")
    theirs_source = write_files(work / "their-kinematics", THEIR_DISTRIBUTION)
    subprocess.run(
        [
            *(sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps"),
            *("--no-build-isolation", "--wheel-dir", str(work / "dist"), str(theirs_source)),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    (their_wheel,) = (work / "dist").glob("kinematics-*.whl")
    both = install([wheel, their_wheel], work / "venv-both")
    arms = {
        # A root conftest.py puts the repository on sys.path, as many robot repositories do.
        "package": (
            ours,
            arm_host(
                work / "package",
                {
                    "conftest.py": "",
                    "kinematics/__init__.py": "from kinematics.dh import dh\n",
                    "kinematics/dh.py": HOST_DH,
                    "tests/test_lab.py": HOST_TEST,
                },
            ),
        ),
        "module": (
            ours,
            arm_host(
                work / "module",
                {
                    "pyproject.toml": '[tool.pytest.ini_options]\npythonpath = ["."]\n',
                    "kinematics.py": HOST_DH,
                    "tests/test_lab.py": HOST_TEST,
                },
            ),
        ),
        "installed": (both, arm_host(work / "installed", {"tests/test_lab.py": THEIR_TEST})),
    }
    for venv, root in arms.values():
        init = venv.run(["kinematics", "init", "models/ur5e.xml", "--ee", UR5E.end_effector], root)
        assert init.returncode == 0, init.stderr
    bare = write_files(
        work / "no-arm", {"pyproject.toml": '[project]\nname = "x"\n', "test_x.py": MODULES_TEST}
    )
    return Hosts(ours, both, arms, bare)


def _passed(run: subprocess.CompletedProcess[str]) -> list[str]:
    """The ``PASSED`` lines of a ``-rA`` run, without the word."""
    return [line.split(" ", 1)[1] for line in run.stdout.splitlines() if line.startswith("PASSED")]


@pytest.mark.parametrize("command", [["pytest"], ["python", "-m", "pytest"]], ids=" ".join)
@pytest.mark.parametrize("host", ["package", "module", "installed"])
def test_a_host_with_its_own_kinematics_module_runs_its_tests_and_the_checks(
    hosts: Hosts, host: str, command: list[str]
) -> None:
    """Own `kinematics` package, module or installed library: its test and the checks pass."""
    venv, root = hosts.arms[host]
    run = venv.run([*command, *PYTEST], root, HYPOTHESIS_PROFILE="dev")
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr
    passed = _passed(run)
    assert any(re.fullmatch(r"tests/test_lab\.py::test_lab_\w+", line) for line in passed), passed
    # The checks' ids are relative to the installed checks folder (outside the rootdir).
    for check in ("test_spec_gate.py::test_mjcf_kinematics", "test_fk_agreement.py::test_end"):
        assert any(line.startswith(check) and line.endswith("[ur5e]") for line in passed), passed


def test_a_kinematics_distribution_installs_beside_ours_and_neither_overwrites_the_other(
    hosts: Hosts,
) -> None:
    """Both RECORDs: no file in common, every hashed file still holds the bytes it installed."""
    read = hosts.both.run(["python", "-c", RECORDS], hosts.bare)
    assert read.returncode == 0, read.stderr
    records: dict[str, list[tuple[str, bool | None]]] = json.loads(read.stdout)
    ours, theirs = ({f for f, _ in records[name]} for name in ("arm-kinematics-gate", "kinematics"))
    assert any(f.startswith("arm_kinematics_gate/") for f in ours)
    assert not any(f.startswith("kinematics/") for f in ours)
    assert "kinematics/__init__.py" in theirs
    assert not ours & theirs
    assert [f for rows in records.values() for f, ok in rows if ok is False] == []


def test_with_no_arm_the_plugin_imports_only_its_start_up_modules(
    hosts: Hosts, tmp_path: Path
) -> None:
    """No arm: the plugin adds no third-party module, and of ours only the small start-up ones."""
    modules = {}
    for plugin, blocked in (("on", []), ("off", ["-p", "no:arm_kinematics_gate"])):
        out = tmp_path / f"modules-{plugin}.json"
        run = hosts.ours.run(
            ["python", "-m", "pytest", "-q", "-p", "no:cacheprovider", *blocked],
            hosts.bare,
            MODULES_OUT=str(out),
        )
        assert run.returncode == 0, run.stdout + run.stderr
        modules[plugin] = set(json.loads(out.read_text(encoding="utf-8")))
    added = modules["on"] - modules["off"]
    ours = {m for m in added if m.split(".")[0] == "arm_kinematics_gate"}
    assert ours == START_MODULES
    assert all(m.split(".")[0] in sys.stdlib_module_names for m in added - ours), added - ours
