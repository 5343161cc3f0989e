"""`kinematics trajectories` writes the side-by-side table of wrist-jump cures."""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import CX4_MJCF
from kinematics.cli import main
from kinematics.trajectory_report import methods

# A check of a command of this program, not of the arm under --mjcf.
pytestmark = pytest.mark.selftest


@pytest.mark.cx4
def test_report_lists_every_cure_for_every_path_set(tmp_path: Path) -> None:
    """A short run writes one row per cure in each path set, with figures, atomically."""
    out = tmp_path / "reports" / "trajectories.md"
    status = main(
        [
            "trajectories",
            str(CX4_MJCF),
            "--ee",
            "end_effector",
            "-o",
            str(out),
            "--path",
            "-0.18",
            "0.30",
            "0.04",
            "-0.18",
            "0.29",
            "0.04",
            "--segments",
            "0",
        ]
    )
    assert status == 0
    text = out.read_text()
    assert text.count("## ") == 2
    for method in methods():
        assert text.count(f"| {method.label} | ") == 2
    assert [p.name for p in out.parent.iterdir()] == ["trajectories.md"]


def test_negative_segment_count_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    """A negative --segments is a usage error (exit 2)."""
    with pytest.raises(SystemExit) as exit_info:
        main(["trajectories", str(CX4_MJCF), "--ee", "end_effector", "--segments", "-1"])
    assert exit_info.value.code == 2
    assert "must be >= 0" in capsys.readouterr().err
