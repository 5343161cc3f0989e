"""Task tables: the user's targets, grids, paths and regions, read and validated."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from arm_kinematics_gate.errors import TaskFormatError
from arm_kinematics_gate.model.task import (
    DEFAULT_MAX_STEP_DEG,
    DEFAULT_POSITION_TOLERANCE,
    DEFAULT_SPACING,
    describe_task,
    find_task,
    load_task,
    task_from_toml,
    task_path_for,
)
from tests.arms import CX4_SPEC, CX4_TASK

MINIMAL = """format = 1
[[target]]
name = "reach"
position = [0.3, 0.2, 0.1]
[[path]]
name = "sweep"
start = [0.3, 0.2, 0.1]
end = [0.3, 0.0, 0.1]
"""


def test_the_task_table_sits_beside_the_spec_by_name() -> None:
    """<arm>.task.toml beside <arm>.kinematics.toml; the CX4's is found and described."""
    assert task_path_for(Path("m/ur5e.kinematics.toml")) == Path("m/ur5e.task.toml")
    assert task_path_for(CX4_SPEC) == CX4_TASK
    assert describe_task(CX4_SPEC) == f"`{CX4_TASK}`: 2 targets, 1 grid, 1 path, 1 region"
    assert find_task(Path("m/none.kinematics.toml")) is None


def test_omitted_tolerances_and_spacings_take_the_stated_defaults() -> None:
    """A minimal table reads with the documented defaults."""
    table = task_from_toml(MINIMAL)
    assert table.position_tolerance == DEFAULT_POSITION_TOLERANCE
    (path,) = table.paths
    assert (path.spacing, path.max_step_deg) == (DEFAULT_SPACING, DEFAULT_MAX_STEP_DEG)
    assert table.target("reach").rotation is None


def test_the_cx4_table_holds_the_chapter_grid_in_its_order() -> None:
    """18 points, x slowest and z fastest, the chapter's 1 mm acceptance."""
    (grid,) = load_task(CX4_TASK).grids
    points = grid.points()
    assert points.shape == (18, 3)
    np.testing.assert_array_equal(points[:2], [[-0.35, -0.2, 0.08], [-0.35, -0.2, 0.18]])
    assert grid.tolerance == 1e-3


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("format = 1", "format = 2", "at format: expected format = 1, got 2"),
        ('name = "reach"', "", "at target[0]: missing or empty 'name'"),
        ("[0.3, 0.2, 0.1]\n[[path]]", "[0.3, 0.2]\n[[path]]", "position: expected 3 numbers"),
        ('name = "reach"', 'name = "reach"\nposition_ = 1', "unknown field(s) 'position_'"),
        ("end = [0.3, 0.0, 0.1]", "end = [0.3, 0.2, 0.1]", "start and end are the same point"),
        ('name = "sweep"', 'name = "sweep"\nspacing = 0', "spacing: must be > 0"),
        (
            'name = "reach"',
            'name = "reach"\nrotation = [[1, 0, 0], [0, 1, 0], [0, 0, 2]]',
            "not a proper rotation matrix",
        ),
        ("[0.3, 0.2, 0.1]\n[[path]]", "[0.3, 0.2, nan]\n[[path]]", "is not a finite number"),
    ],
)
def test_a_malformed_table_names_the_field(old: str, new: str, message: str) -> None:
    """Every malformed field is a TaskFormatError naming the file and the field."""
    with pytest.raises(TaskFormatError, match="bad task table '<string>'") as info:
        task_from_toml(MINIMAL.replace(old, new, 1))
    assert message in str(info.value)


def test_names_are_unique_and_an_unknown_target_lists_them() -> None:
    """Two targets of one name are refused; asking for a missing one lists the names."""
    twice = MINIMAL + '[[target]]\nname = "reach"\nposition = [0.1, 0.1, 0.1]\n'
    with pytest.raises(TaskFormatError, match="name 'reach' is used twice"):
        task_from_toml(twice)
    with pytest.raises(TaskFormatError, match="no target 'pick'; targets: 'reach'"):
        task_from_toml(MINIMAL).target("pick")
