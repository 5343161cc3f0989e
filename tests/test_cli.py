"""The command line: `kinematics spec` regenerates the reviewed spec; bad input exits 2."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from conftest import CX4_MJCF, CX4_SPEC, ROOT
from kinematics.cli import main

pytestmark = pytest.mark.selftest


@pytest.mark.cx4
def test_spec_command_regenerates_the_committed_spec_byte_for_byte(tmp_path: Path) -> None:
    """Regenerating from the unchanged MJCF reproduces the committed file exactly."""
    out = tmp_path / "regenerated.toml"
    assert main(["spec", str(CX4_MJCF), "--ee", "end_effector", "-o", str(out)]) == 0
    assert out.read_text() == CX4_SPEC.read_text()


def test_spec_command_prints_to_stdout_without_output_file(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Without -o the spec goes to standard output."""
    assert main(["spec", str(CX4_MJCF), "--ee", "end_effector"]) == 0
    assert 'end_effector = "end_effector"' in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["spec", "missing.xml", "--ee", "x"], "cannot load MJCF 'missing.xml': no such file"),
        (
            ["spec", str(CX4_MJCF), "--ee", "nope"],
            "unknown end effector 'nope'; sites: 'end_effector'",
        ),
    ],
)
def test_bad_input_is_one_line_on_stderr_and_exit_2(args: list[str], message: str) -> None:
    """The installed command prints one error line, no traceback, and exits with status 2."""
    result = subprocess.run(
        [sys.executable, "-m", "kinematics", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode == 2
    assert result.stdout == ""
    (line,) = result.stderr.splitlines()
    assert line.startswith(f"kinematics: error: {message}")
