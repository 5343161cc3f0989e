"""A user's world for end-to-end tests: this project built as a wheel, a fresh venv, a repo.

The wheel is built from this checkout (``pip wheel``) and installed into a new virtual environment,
exactly the files a user gets. Its dependencies (numpy, mujoco, pytest, ...) are not ours and would
take minutes to download into every test run, so the new environment borrows them from the one
running the tests: a ``.pth`` line appends that environment's site-packages to ``sys.path``. Only
plain paths are added that way (a ``.pth`` inside a ``.pth``-added folder is not processed), so this
checkout's editable install is not active there: ``import arm_kinematics_gate`` finds the wheel's
copy, and so do pytest's entry points and the ``kinematics`` console script.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from dataclasses import dataclass
from pathlib import Path

from tests.arms import ROOT

# What a build of the checkout must not see: VCS data, earlier builds, caches, environments.
NOT_SOURCE = (".git", "build", "dist", "*.egg-info", "__pycache__", ".*_cache", ".venv*", "reports")


@dataclass(frozen=True)
class Installed:
    """A fresh environment holding the built wheel.

    Attributes:
        wheel: the wheel file.
        python: the environment's interpreter.
        bin: its scripts folder (``kinematics`` is there).
    """

    wheel: Path
    python: Path
    bin: Path

    def run(
        self, args: list[str], cwd: Path, timeout: float = 600, **env: str
    ) -> subprocess.CompletedProcess[str]:
        """Run a command of the environment (``kinematics ...`` or ``python ...``) in ``cwd``."""
        head = [str(self.python)] if args[0] == "python" else [str(self.bin / args[0])]
        variables = {k: v for k, v in os.environ.items() if not k.startswith("PYTEST_")}
        variables["PATH"] = f"{self.bin}{os.pathsep}{variables.get('PATH', '')}"
        variables.pop("VIRTUAL_ENV", None)
        return subprocess.run(
            [*head, *args[1:]],
            cwd=cwd,
            env={**variables, **env},
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )


def build_wheel(work: Path) -> Path:
    """Build this project's wheel into ``work / "dist"``; returns the wheel file.

    The wheel is built from a copy of the checkout: setuptools keeps a ``build/`` folder in
    the source tree, and a module removed since an earlier build would ride along from there.
    """
    source = shutil.copytree(ROOT, work / "source", ignore=shutil.ignore_patterns(*NOT_SOURCE))
    dist = work / "dist"
    subprocess.run(
        [
            *(sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps"),
            *("--no-build-isolation", "--wheel-dir", str(dist), str(source)),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    (wheel,) = dist.glob("arm_kinematics_gate-*.whl")
    return wheel


def install(wheels: list[Path], venv: Path) -> Installed:
    """A new venv at ``venv`` holding ``wheels`` (ours first) and borrowing their dependencies."""
    subprocess.run(
        [sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120
    )
    python = venv / "bin" / "python"
    purelib = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    outer = sysconfig.get_paths()["purelib"]
    Path(purelib, "borrowed_dependencies.pth").write_text(outer + "\n", encoding="utf-8")
    # pytest's console script, as installing pytest would write it: the borrowed packages bring
    # their modules, not their scripts. A script puts its own folder first on sys.path, not the
    # current one (python -m pytest does), and the tests run both.
    launcher = venv / "bin" / "pytest"
    launcher.write_text(
        f"#!{python}\nimport sys\nfrom pytest import console_main\nsys.exit(console_main())\n",
        encoding="utf-8",
    )
    launcher.chmod(0o755)
    subprocess.run(
        [
            *(sys.executable, "-m", "pip", "--python", str(python)),
            *("install", "--quiet", "--no-deps", *map(str, wheels)),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    return Installed(wheels[0], python, venv / "bin")
