"""The jump region: chosen from each arm's own conditioning, a true floor, a bound that follows."""

from __future__ import annotations

import math
import re
from dataclasses import replace

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.checks.strategies import box_points
from arm_kinematics_gate.errors import (
    NoStraightSegmentsError,
    ParameterError,
    RegionNotFoundError,
)
from arm_kinematics_gate.ik import SolverName, make_solver
from arm_kinematics_gate.model.task import load_task
from arm_kinematics_gate.trajectory.path import solve_path, straight_line
from arm_kinematics_gate.trajectory.region import (
    JumpRegion,
    RegionSearch,
    find_jump_region,
    measure_region,
)
from tests.arms import (
    CX4_EE,
    CX4_MJCF,
    CX4_TASK,
    MANIPULATOR,
    OTHER_ARMS,
    PUSHER,
    REACHER,
    MenagerieArm,
)

ARMS = (MenagerieArm(CX4_MJCF, CX4_EE), *OTHER_ARMS)
# A search small enough for tests of its parameters and errors (~50 ms).
QUICK = RegionSearch(draws=32, homes=2, grid=3, segments=1)
# Independent sample: points solved from home, and segments walked from it, as the check does.
SAMPLE_POINTS = 60
SAMPLE_SEGMENTS = 4
# Central differences of the hand FK at this step [rad] agree with the analytic Jacobian to
# ~h^2 * |d3 FK| < 1e-9 m/rad: far inside the tolerance on sigma below.
DIFFERENCE_STEP = 1e-5
SIGMA_TOLERANCE = 1e-7


@pytest.fixture(scope="module", params=ARMS, ids=lambda case: case.id)
def surveyed(request: pytest.FixtureRequest) -> tuple[Arm, JumpRegion]:
    """Each arm and the region found for it with the default search, once per arm."""
    case: MenagerieArm = request.param
    arm = Arm.load(case.mjcf, case.end_effector)
    return arm, find_jump_region(arm)


@pytest.fixture(scope="module")
def sample(surveyed: tuple[Arm, JumpRegion]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points drawn in the box with another seed, their solutions from home, and segment q."""
    arm, region = surveyed
    rng = np.random.default_rng(2024)
    solver = make_solver(SolverName.OURS, arm, continuity=True)
    points = rng.uniform(region.lower, region.upper, size=(SAMPLE_POINTS, 3))
    solutions = np.array([solver.solve(p, region.home).q for p in points])
    walked = [
        result.q
        for start, end in rng.uniform(region.lower, region.upper, size=(SAMPLE_SEGMENTS, 2, 3))
        for result in solve_path(solver, straight_line(start, end, region.spacing), region.home)
    ]
    return points, solutions, np.array(walked)


def sigma_by_differences(arm: Arm, q: np.ndarray, rank: int = 3) -> float:
    """The position Jacobian's smallest nonzero singular value by central differences (hand FK).

    ``rank``: how many are nonzero, 2 for a planar tool.
    """
    n = arm.spec.n_joints
    offsets = DIFFERENCE_STEP * np.eye(n)
    positions = arm.hand.forward(np.concatenate([q + offsets, q - offsets]))[:, :3, 3]
    jac = (positions[:n] - positions[n:]).T / (2 * DIFFERENCE_STEP)
    return float(np.linalg.svd(jac, compute_uv=False)[rank - 1])


def test_every_arm_gets_a_region_above_its_base_and_clear_of_its_axis(
    surveyed: tuple[Arm, JumpRegion],
) -> None:
    """A cube on the arm's side of its mounting face (z >= 0), edge / 3 or more off the z axis."""
    arm, region = surveyed
    edge = region.size[0]
    np.testing.assert_allclose(region.size, edge, rtol=1e-12)
    assert region.lower[2] >= 0.0  # every arm here stands on z = 0 with its first axis along z
    nearest = np.clip([0.0, 0.0], region.lower[:2], region.upper[:2])
    # The clearance is 0.1 of the reach and the edge at most 0.3 of it.
    assert np.linalg.norm(nearest) >= edge / 3
    np.testing.assert_allclose(
        arm.mujoco.position(region.home), (region.lower + region.upper) / 2, atol=1e-12
    )


def test_box_points_are_reached_on_the_home_branch_clear_of_the_limits(
    surveyed: tuple[Arm, JumpRegion], sample: tuple[np.ndarray, np.ndarray, np.ndarray]
) -> None:
    """Points the search never saw: reached from home to 1e-6 m, near home, 10 % off the limits."""
    arm, region = surveyed
    points, solutions, walked = sample
    reached = np.array([arm.mujoco.position(q) for q in solutions])
    assert np.linalg.norm(reached - points, axis=1).max() <= 1e-6
    home_point = arm.mujoco.position(region.home)
    moved = np.linalg.norm(solutions - region.home, axis=1)
    allowed = (1 + region.margin) * np.linalg.norm(points - home_point, axis=1) / region.sigma_min
    assert np.all(moved <= allowed)
    span = arm.spec.upper - arm.spec.lower
    for q in (*solutions, *walked):
        assert np.all(q >= arm.spec.lower + 0.1 * span)
        assert np.all(q <= arm.spec.upper - 0.1 * span)


def test_sigma_min_is_a_floor_over_an_independent_sample(
    surveyed: tuple[Arm, JumpRegion], sample: tuple[np.ndarray, np.ndarray, np.ndarray]
) -> None:
    """Hand-FK difference Jacobians at points and segments the search never saw: sigma >= floor."""
    arm, region = surveyed
    _, solutions, walked = sample
    sigmas = [sigma_by_differences(arm, q) for q in (*solutions, *walked)]
    assert min(sigmas) >= region.sigma_min - SIGMA_TOLERANCE


def test_the_bound_follows_from_the_floor_and_says_so(surveyed: tuple[Arm, JumpRegion]) -> None:
    """Bound = 5 mm / sigma_min + 10 %, the limit push within its 30 % share, all in one line."""
    arm, region = surveyed
    first_order = math.degrees(0.005 / region.sigma_min)
    assert region.bound_deg == pytest.approx(1.1 * first_order, rel=1e-12)
    assert region.push <= 0.3 * 0.005 / region.sigma_min
    line = region.statement
    assert "\n" not in line
    for figure in (f"{region.sigma_min:.4f} m/rad", f"{first_order:.2f} deg", "10%"):
        assert figure in line
    assert f"bound {region.bound_deg:.2f} deg" in line
    assert arm.mjcf.name in line


def test_the_search_is_deterministic_and_its_seed_matters() -> None:
    """The same search gives the same region bit for bit; another seed, another home."""
    arm = Arm.load(CX4_MJCF, CX4_EE)
    first, again = find_jump_region(arm, QUICK), find_jump_region(arm, QUICK)
    for name in ("lower", "upper", "home"):
        np.testing.assert_array_equal(getattr(first, name), getattr(again, name))
    assert (first.sigma_min, first.push, first.samples) == (
        again.sigma_min,
        again.push,
        again.samples,
    )
    other = find_jump_region(arm, replace(QUICK, seed=1))
    assert not np.array_equal(first.home, other.home)


def test_a_given_box_is_measured_on_its_home_branch() -> None:
    """measure_region on a found region's own box and home finds its floor again."""
    arm = Arm.load(CX4_MJCF, CX4_EE)
    found = find_jump_region(arm, QUICK)
    again = measure_region(arm, found.lower, found.upper, found.home, QUICK)
    assert again.sigma_min == found.sigma_min
    assert again.bound_deg == found.bound_deg


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("spacing", 0.0),
        ("spacing", math.nan),
        ("spacing", None),
        ("keep", "half"),
        ("margin", -0.1),
        ("push_share", 0.5),  # sqrt(1 + 0.25) = 1.118 > 1.1: the 10 % margin cannot cover it
        ("edge", 1.5),
        ("min_edge", 0.4),  # above edge = 0.3
        ("limit_margin", 0.25),
        ("axis_clearance", math.inf),
        ("keep", 0.0),
        ("draws", 0),
        ("homes", 300),  # more than the 256 draws
        ("grid", 1),
        ("segments", -1),
        ("seed", 1.5),
        ("draws", True),
    ],
)
def test_bad_search_parameters_raise_a_parameter_error_naming_them(
    field: str, value: object
) -> None:
    """Each parameter out of its range raises ParameterError naming it and the requirement."""
    with pytest.raises(ParameterError, match=f"^{field}=") as caught:
        RegionSearch(**{field: value})  # type: ignore[arg-type]
    assert caught.value.parameter == field


@pytest.mark.parametrize(
    ("changes", "names"),
    [
        ({"upper": np.array([0.1, 0.1, -0.1])}, "lower, upper"),
        ({"lower": np.zeros(2)}, "lower, upper"),
        ({"sigma_min": 0.0}, "sigma_min"),
        ({"push": -1e-3}, "push"),
        ({"spacing": math.inf}, "spacing"),
    ],
)
def test_bad_region_values_raise_a_parameter_error(changes: dict[str, object], names: str) -> None:
    """A region with an empty box, no conditioning, a negative push or no spacing is refused."""
    values: dict[str, object] = {
        "arm": "test arm",
        "lower": np.zeros(3),
        "upper": np.full(3, 0.1),
        "home": np.zeros(6),
        "sigma_min": 0.1,
        "push": 0.0,
        "spacing": 0.005,
        "margin": 0.1,
        "samples": 1,
    }
    with pytest.raises(ParameterError) as caught:
        JumpRegion(**{**values, **changes})  # type: ignore[arg-type]
    assert caught.value.parameter == names


TWO_HINGES = """
<mujoco model="two_hinges">
  <worldbody>
    <body name="link1">
      <joint name="j1" type="hinge" axis="0 1 0" range="-90 90"/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
      <body name="link2" pos="0.3 0 0">
        <joint name="j2" type="hinge" axis="{axis}" range="{range}"/>
        <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
        <site name="tip" pos="0.3 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def two_hinges(j2_axis: str, j2_range: str) -> Arm:
    """A two-hinge arm whose first axis is y: the second parallel (planar) or not."""
    xml = TWO_HINGES.replace("{axis}", j2_axis).replace("{range}", j2_range)
    return Arm.from_model(mujoco.MjModel.from_xml_string(xml), "tip", mjcf="two_hinges.xml")


def test_a_planar_arm_gets_a_square_in_its_plane() -> None:
    """Two parallel hinges move the tool in x-z only: the region is flat in y, square in x-z."""
    region = find_jump_region(two_hinges("0 1 0", "20 150"), QUICK)
    assert region.size[1] == 0.0
    assert region.lower[1] == 0.0
    assert region.size[0] > 0.0
    assert region.size[2] == pytest.approx(region.size[0], rel=1e-12)


def test_an_arm_whose_tool_moves_on_a_curved_surface_raises_naming_it() -> None:
    """Two crossed hinges move the tool on a torus: no straight segment, so no region."""
    with pytest.raises(NoStraightSegmentsError, match=r"two_hinges\.xml \(site 'tip'\).*rank 2"):
        find_jump_region(two_hinges("0 0 1", "-90 90"), QUICK)


def test_an_arm_without_a_region_says_what_was_tried() -> None:
    """When no home passes, the error lists the homes, edges, floor and every rejection."""
    arm = Arm.load(CX4_MJCF, CX4_EE)
    # Asking every box for the best draw's sigma everywhere leaves none standing.
    search = replace(QUICK, homes=8, keep=1.0)
    with pytest.raises(RegionNotFoundError) as caught:
        find_jump_region(arm, search)
    message = str(caught.value)
    assert "cx4_a601c_simulation.xml (site 'end_effector')" in message
    for part in ("the 8 best-conditioned of 32 configurations", "seed 0", "x the best"):
        assert part in message
    assert re.search(r"cubes of edge \d\.\d{3}, \d\.\d{3}, .* m \(reach \d\.\d{3} m\)", message)
    assert re.search(r"rejected: \d+ sigma below the floor", message)
    assert re.search(r"nearest miss: box x \[.*\] m on home q = \[.*\] deg, \d+ survey", message)


def test_a_given_box_is_refused_out_of_reach_or_away_from_its_home() -> None:
    """A box reaching past the arm's reach is refused; so is a home whose tool is outside it."""
    arm = Arm.load(CX4_MJCF, CX4_EE)
    home = np.zeros(arm.spec.n_joints)
    tool = arm.mujoco.position(home)
    with pytest.raises(RegionNotFoundError, match="a point not reached from home"):
        measure_region(arm, tool - 0.05, tool + np.array([2.0, 0.05, 0.05]), home, QUICK)
    with pytest.raises(ParameterError, match=r"^home=.*is not in the box"):
        measure_region(arm, tool + 0.1, tool + 0.2, home, QUICK)


@settings(max_examples=50, deadline=None)
@given(point=box_points(np.array([-0.2, 0.1, 0.0]), np.array([0.3, 0.2, 1e-3])))
def test_box_points_stay_inside_their_box(point: np.ndarray) -> None:
    """The shared box strategy draws (3,) points inside the box, faces included."""
    assert point.shape == (3,)
    assert np.all(point >= [-0.2, 0.1, 0.0])
    assert np.all(point <= [0.3, 0.2, 1e-3])


def test_a_given_box_is_used_as_it_is_on_the_home_with_the_highest_floor() -> None:
    """The CX4's own [[region]]: the region is that box, measured on a home solved inside it."""
    arm = Arm.load(CX4_MJCF, CX4_EE)
    table = load_task(CX4_TASK).regions[0]
    region = find_jump_region(arm, QUICK, box=(table.lower, table.upper))
    np.testing.assert_array_equal(region.lower, table.lower)
    np.testing.assert_array_equal(region.upper, table.upper)
    again = measure_region(arm, region.lower, region.upper, region.home, QUICK)
    assert again.sigma_min == region.sigma_min
    with pytest.raises(RegionNotFoundError, match=r"the centre of the box x \[2\.000.*not reached"):
        find_jump_region(arm, QUICK, box=([2.0, 2.0, 2.0], [2.1, 2.1, 2.1]))


# Arms from outside Menagerie and the world axis their tool cannot move along (None: 3-D).
REAL = {PUSHER: None, REACHER: 2, MANIPULATOR: 1}


@pytest.fixture(scope="module", params=list(REAL), ids=lambda case: case.id)
def real_surveyed(request: pytest.FixtureRequest) -> tuple[Arm, JumpRegion, int | None]:
    """The one-sided-range pusher and the planar arms, the region of each, its fixed axis."""
    arm = Arm.load(request.param.mjcf, request.param.end_effector)
    return arm, find_jump_region(arm), REAL[request.param]


def test_real_arms_get_a_region_in_the_axes_their_tool_moves_along(
    real_surveyed: tuple[Arm, JumpRegion, int | None],
) -> None:
    """The pusher a cube, the planar arms a square in their plane, a sample reached in it.

    Points solved from home are reached, 10 % off every limited joint's limits, above the
    floor by hand-FK differences.
    """
    arm, region, fixed = real_surveyed
    moving = [axis for axis in range(3) if axis != fixed]
    np.testing.assert_allclose(region.size[moving], region.size[moving[0]], rtol=1e-12)
    assert fixed is None or region.size[fixed] == 0.0
    solver = make_solver(SolverName.OURS, arm, continuity=True)
    limited = np.isfinite(arm.spec.lower) & np.isfinite(arm.spec.upper)
    lower, upper = arm.spec.lower[limited], arm.spec.upper[limited]
    rank, rng = 3 if fixed is None else 2, np.random.default_rng(2024)
    for point in rng.uniform(region.lower, region.upper, size=(SAMPLE_POINTS // 3, 3)):
        q = solver.solve(point, region.home).q
        assert np.linalg.norm(arm.mujoco.position(q) - point) <= 1e-6
        assert np.all(q[limited] >= lower + 0.1 * (upper - lower))
        assert np.all(q[limited] <= upper - 0.1 * (upper - lower))
        assert sigma_by_differences(arm, q, rank) >= region.sigma_min - SIGMA_TOLERANCE
