"""`kinematics trajectories` writes the side-by-side table of wrist-jump cures."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.cli.main import main
from arm_kinematics_gate.errors import ParameterError
from arm_kinematics_gate.trajectory.cures import (
    PathSet,
    measure,
    methods,
    random_segments,
    render_cures,
)
from arm_kinematics_gate.trajectory.path import straight_line
from tests.arms import CX4_MJCF, CX4_SPEC, OTHER_ARMS


def test_report_lists_every_cure_for_every_path_set(tmp_path: Path) -> None:
    """A short run writes one row per cure in each path set, with figures, atomically."""
    out = tmp_path / "reports" / "trajectories.md"
    status = main(
        [
            "trajectories",
            str(CX4_SPEC),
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
    assert text.count("| success | branch switches |") == 2
    for method in methods():
        assert text.count(f"| {method.label} | ") == 2
    # The report and its jump plot, nothing else (each written atomically); the report links it.
    assert sorted(p.name for p in out.parent.iterdir()) == [
        "trajectories-jump.png",
        "trajectories.md",
    ]
    assert "](trajectories-jump.png)" in text
    assert (out.parent / "trajectories-jump.png").read_bytes().startswith(b"\x89PNG")


def test_an_arm_without_a_decomposition_gets_an_unavailable_analytic_row() -> None:
    """On the 7-joint Panda the analytic row says why it cannot run; the others say n/a."""
    case = OTHER_ARMS[1]
    panda = Arm.load(case.mjcf, case.end_effector)
    start = panda.mujoco.position([0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0])
    paths = PathSet("short", (straight_line(start, start + np.array([0.01, 0.0, 0.0]), 0.005),))
    analytic, ikpy = methods()[-1], methods()[0]
    rows = [measure(panda, analytic, paths), measure(panda, ikpy, paths)]
    assert "no known analytic IK decomposition" in rows[0].unavailable
    assert np.isnan(rows[0].max_joint_deg)
    assert rows[1].switches is None
    text = render_cures(panda, rows)
    assert f"| {analytic.label} | — | — | — | — | — | n/a: no known analytic" in text
    assert text.count("n/a (no known decomposition)") == 1


def test_negative_segment_count_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    """A negative --segments is a usage error (exit 2)."""
    with pytest.raises(SystemExit) as exit_info:
        main(["trajectories", str(CX4_MJCF), "--ee", "end_effector", "--segments", "-1"])
    assert exit_info.value.code == 2
    assert "must be >= 0" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("box", "message"),
    [
        (((0, 0, 0), (-0.1, 0.1, 0.1)), "each upper corner must exceed the lower"),
        (((0, 0, 0), (0.01, 0.01, 0.01)), "diagonal is shorter than 5 cm"),
        (((0, 0, 0), (0.029, 0.029, 0.029)), "too small for 5-30 cm segments"),
    ],
)
def test_a_box_that_cannot_hold_segments_is_refused_not_looped_on(
    box: tuple[tuple[float, ...], tuple[float, ...]], message: str
) -> None:
    """Inverted or tiny boxes raise ParameterError instead of drawing for ever."""
    with pytest.raises(ParameterError, match=message):
        random_segments(box, 3, np.random.default_rng(0))


def test_random_segments_are_5_to_30_cm_and_inside_the_box() -> None:
    """Every drawn segment has both ends in the box and a length in [5, 30] cm."""
    lower, upper = np.array([-0.45, -0.2, 0.02]), np.array([-0.25, 0.2, 0.2])
    for p, q in random_segments((lower, upper), 50, np.random.default_rng(1)):
        for end in (p, q):
            assert np.all(end >= lower)
            assert np.all(end <= upper)
        assert 0.05 <= np.linalg.norm(q - p) <= 0.30
