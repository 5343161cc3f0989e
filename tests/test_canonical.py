"""The canonical spec form: one text per kinematics, unit vectors, a fixed quaternion sign."""

from __future__ import annotations

import math

import mujoco
import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from arm_kinematics_gate.model.canonical import (
    DECIMALS,
    canonical_axis,
    canonical_quat,
    fix_sign,
    rounded,
)
from arm_kinematics_gate.model.extract import extract_spec
from arm_kinematics_gate.model.spec_file import spec_from_toml, spec_to_toml
from arm_kinematics_gate.transforms import quat_angle

components = st.floats(-1, 1, allow_nan=False)
quaternions = st.tuples(components, components, components, components).filter(
    lambda q: math.fsum(v * v for v in q) > 1e-6
)
axes = st.tuples(components, components, components).filter(
    lambda a: math.fsum(v * v for v in a) > 1e-6
)
# Powers of two scale a vector without round-off, so its unit vector is exactly the same.
exact_scales = st.integers(-20, 20).map(lambda k: 2.0**k)


def satisfies_sign_rule(q: tuple[float, ...]) -> bool:
    leading = next(v for v in q if v != 0)
    return leading > 0


@given(q=quaternions)
def test_canonical_quaternion_is_unit_rounded_and_signed(q: tuple[float, ...]) -> None:
    """Unit to 1e-12, on the 1e-12 grid, w > 0 (or the first non-zero positive), same rotation."""
    c = canonical_quat(q)
    # Rounding moves a unit quaternion's norm by at most 1e-12; 1e-15 is the norm's round-off.
    assert abs(math.sqrt(math.fsum(v * v for v in c)) - 1) <= 1e-12 + 1e-15
    assert all(v == round(v, DECIMALS) for v in c)
    assert satisfies_sign_rule(c)
    assert quat_angle(c, q) <= 2e-12


def test_a_quaternion_on_the_grid_but_off_unit_by_more_than_rounding_is_normalised() -> None:
    """(1, 1e-6, 1e-6, 1e-6) is 1.5e-12 off unit: its canonical form is within 1e-12."""
    c = canonical_quat((1.0, 1e-6, 1e-6, 1e-6))
    assert abs(math.sqrt(math.fsum(v * v for v in c)) - 1) <= 1e-12
    assert canonical_quat(c) == c


@given(q=quaternions, scale=exact_scales, negate=st.booleans())
def test_negated_or_scaled_quaternions_have_one_canonical_form(
    q: tuple[float, ...], scale: float, negate: bool
) -> None:
    """q, -q and 2^k q are one rotation and one canonical quaternion."""
    factor = -scale if negate else scale
    assert canonical_quat([factor * v for v in q]) == canonical_quat(q)


@given(axis=axes, scale=exact_scales)
def test_scaled_axes_have_one_canonical_form_and_keep_their_sign(
    axis: tuple[float, ...], scale: float
) -> None:
    """An axis of any length is one unit axis; the reversed axis stays reversed."""
    c = canonical_axis(axis)
    assert canonical_axis([scale * v for v in axis]) == c
    assert canonical_axis([-v for v in axis]) == tuple(-v + 0.0 for v in c)
    assert abs(math.sqrt(math.fsum(v * v for v in c)) - 1) <= 1e-12


def test_half_turn_with_a_round_off_w_gets_the_sign_of_its_vector_part() -> None:
    """A w of +-6e-17 (a half turn through euler) rounds to 0; then x, y, z decide the sign."""
    assert canonical_quat((6e-17, 0, 0, -1)) == canonical_quat((-6e-17, 0, 0, 1)) == (0, 0, 0, 1)
    assert fix_sign((-0.0, 0.0, -1.0, 0.0)) == (0.0, 0.0, 1.0, 0.0)


def test_values_are_rounded_to_1e_12_without_negative_zero() -> None:
    """Compiler round-off disappears, decimals come back as written, -0 is 0."""
    assert rounded(3.1415930000000004) == 3.141593
    assert rounded(-1.2246467991473532e-16) == 0.0
    assert math.copysign(1, rounded(-0.0)) == 1
    assert rounded(0.1 + 0.2) == 0.3


def test_degree_and_radian_files_of_one_arm_give_one_text() -> None:
    """Ranges and Euler angles in degrees compile with other round-off; the text is the same."""

    def text(head: str, rng: str, euler: str) -> str:
        model = mujoco.MjModel.from_xml_string(
            f'<mujoco model="m"><compiler angle="{head}"/><worldbody>'
            f'<body name="a" euler="{euler}"><joint name="j" range="{rng}"/>'
            '<geom size=".1"/></body></worldbody></mujoco>'
        )
        return spec_to_toml(extract_spec(model, "a"))

    radians = f"{-math.pi:.17g} {math.pi / 3:.17g}"
    euler_rad = f"0 {math.pi / 2:.17g} {math.pi:.17g}"
    assert text("degree", "-180 60", "0 90 180") == text("radian", radians, euler_rad)


def test_extracted_rotations_follow_the_sign_rule() -> None:
    """A body written with a negated quaternion is extracted with w > 0."""
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body name="a" quat="-1 0 0 0"><joint name="j"/>'
        '<geom size=".1"/></body></worldbody></mujoco>'
    )
    np.testing.assert_array_equal(model.body_quat[1], (-1, 0, 0, 0))  # MuJoCo keeps the sign
    spec = extract_spec(model, "a")
    assert spec.frames[0].rotation == (1.0, 0.0, 0.0, 0.0)
    assert spec_from_toml(spec_to_toml(spec)) == spec
