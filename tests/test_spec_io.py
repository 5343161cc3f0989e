"""Spec files round-trip exactly, and malformed ones are refused naming the field at fault."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from arm_kinematics_gate.errors import SpecFormatError
from arm_kinematics_gate.model.canonical import canonical_spec
from arm_kinematics_gate.model.diff import diff_specs, format_diff
from arm_kinematics_gate.model.spec_file import load_spec, save_spec, spec_from_toml, spec_to_toml
from arm_kinematics_gate.model.types import Frame, FrameKind, Joint, JointType, KinematicSpec

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vec3 = st.tuples(finite, finite, finite)
names = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), min_size=1, max_size=12)


@st.composite
def unit_tuples(draw: st.DrawFn, size: int) -> tuple[float, ...]:
    v = np.array(draw(st.lists(st.floats(-1, 1), min_size=size, max_size=size)))
    if np.linalg.norm(v) < 1e-3:
        v[0] = 1.0
    return tuple(float(x) for x in v / np.linalg.norm(v))


@st.composite
def joints(draw: st.DrawFn, name: str) -> Joint:
    lo = draw(finite)
    return Joint(
        name=name,
        type=draw(st.sampled_from(JointType)),
        axis=draw(unit_tuples(3)),
        anchor=draw(vec3),
        range=draw(st.none() | st.floats(0, 10).map(lambda w: (lo, lo + w))),
        reference=draw(finite),
    )


@st.composite
def specs(draw: st.DrawFn) -> KinematicSpec:
    frame_names = draw(st.lists(names, min_size=1, max_size=5, unique=True))
    joint_names = iter(
        draw(
            st.lists(
                names, min_size=len(frame_names) * 2, unique=True, max_size=len(frame_names) * 2
            )
        )
    )
    frames = []
    for i, name in enumerate(frame_names):
        last = i == len(frame_names) - 1
        kind = draw(st.sampled_from(FrameKind)) if last else FrameKind.BODY
        count = 0 if kind is FrameKind.SITE else draw(st.integers(0, 2))
        frames.append(
            Frame(
                name,
                kind,
                draw(vec3),
                draw(unit_tuples(4)),
                tuple(draw(joints(next(joint_names))) for _ in range(count)),
            )
        )
    return KinematicSpec(model=draw(names), end_effector=frame_names[-1], frames=tuple(frames))


@given(spec=specs())
def test_toml_round_trip_is_exact_canonical_and_keeps_the_kinematics(spec: KinematicSpec) -> None:
    """Any spec, written and read back, is its canonical form bit for bit and writes the same text.

    The canonical form is its own canonical form, has no -0.0, and its rounding (5e-13 at most)
    is invisible to the gate's 1e-9 comparison.
    """
    text = spec_to_toml(spec)
    back = spec_from_toml(text)
    assert back == canonical_spec(spec)
    assert spec_to_toml(back) == text
    assert canonical_spec(back) == back
    assert not re.search(r"-0\.0\b(?!\d)", text)
    changes = diff_specs(spec, back)
    assert not changes, format_diff(changes)


def test_saved_file_loads_back(tmp_path: Path, reviewed_spec: KinematicSpec) -> None:
    """save_spec then load_spec gives the same spec, and leaves no temporary file behind."""
    path = tmp_path / "arm.toml"
    save_spec(reviewed_spec, path, header="a header\nof two lines")
    assert load_spec(path) == reviewed_spec
    assert path.read_text().startswith("# a header\n# of two lines\n")
    assert [p.name for p in tmp_path.iterdir()] == ["arm.toml"]


GOOD = """format = 1
model = "m"
end_effector = "b"
[[frame]]
name = "b"
kind = "body"
translation = [0.0, 0.0, 0.1]
rotation = [1.0, 0.0, 0.0, 0.0]
[[frame.joint]]
name = "j"
type = "hinge"
axis = [0.0, 0.0, 1.0]
anchor = [0.0, 0.0, 0.0]
range = [-1.0, 1.0]
reference = 0.0
"""


def test_minimal_spec_parses() -> None:
    """The minimal valid document used by the error cases below is itself valid."""
    assert spec_from_toml(GOOD).joint_names == ("j",)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("format = 1", "format = 2", "version 2 unknown"),
        ("format = 1", 'format = "1"', "format: expected int, got str"),
        ('model = "m"\n', "", "missing field 'model'"),
        ('kind = "body"', 'kind = "link"', "'link' is not one of 'body', 'site'"),
        ("translation = [0.0, 0.0, 0.1]", "translation = [0.0, 0.1]", "expected 3 finite numbers"),
        ("translation = [0.0, 0.0, 0.1]", "translation = [0.0, 0.0, nan]", "expected 3 finite"),
        ("rotation = [1.0, 0.0, 0.0, 0.0]", "rotation = [2.0, 0.0, 0.0, 0.0]", "unit vector"),
        ('type = "hinge"', 'type = "ball"', "'ball' is not one of 'hinge', 'slide'"),
        ("axis = [0.0, 0.0, 1.0]", "axis = [0.0, 0.0, true]", "expected 3 finite numbers"),
        ("range = [-1.0, 1.0]", "range = [1.0, -1.0]", "lower 1.0 above upper -1.0"),
        ("reference = 0.0", "reference = false", "reference: expected a finite number"),
        ("reference = 0.0", "", "missing field 'reference'"),
        ('end_effector = "b"', 'end_effector = "c"', "'c' is not the last frame"),
        ("[[frame.joint]]", "[frame.joint]", "frame[0] 'b'.joint: expected an array"),
        ("format = 1", "format = 1\n[[[", "not valid TOML"),
        (
            "range = [-1.0, 1.0]",
            "rnage = [-1.0, 1.0]",
            "unknown field\\(s\\) 'rnage'; valid: 'anchor'",
        ),
        ('kind = "body"', 'kind = "body"\ncolour = "red"', "unknown field\\(s\\) 'colour'"),
        ("format = 1", "format = 1\nversion = 2", "top level: unknown field\\(s\\) 'version'"),
    ],
)
def test_malformed_spec_names_the_bad_field(old: str, new: str, message: str) -> None:
    """Each malformed field is refused with a SpecFormatError naming it."""
    assert old in GOOD
    with pytest.raises(SpecFormatError, match=message.replace("[", r"\[")):
        spec_from_toml(GOOD.replace(old, new, 1), source="arm.toml")


def test_duplicated_joint_names_are_refused() -> None:
    """Two joints with one name cannot be told apart in q: refused."""
    text = GOOD + GOOD[GOOD.index("[[frame.joint]]") :]
    with pytest.raises(SpecFormatError, match=r"duplicated joint names \['j'\]"):
        spec_from_toml(text)


@pytest.mark.parametrize("make", [lambda p: p / "missing.toml", lambda p: p])
def test_missing_or_directory_spec_file_is_a_spec_error(
    tmp_path: Path, make: Callable[[Path], Path]
) -> None:
    """A missing path or a directory raises SpecFormatError naming the path."""
    path = make(tmp_path)
    with pytest.raises(SpecFormatError, match=str(path)):
        load_spec(path)
