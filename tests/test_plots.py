"""The report's figures draw what they claim, as PNGs, without touching pyplot's global state."""

from __future__ import annotations

import json
import struct

import matplotlib.pyplot as plt
import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.fk.tolerance import FK_POSITION_M
from arm_kinematics_gate.model.types import JointType
from arm_kinematics_gate.verify.junit import JUMP_PATH_PROPERTY, Check, Outcome
from arm_kinematics_gate.verify.plots import (
    DPI,
    chain_figure,
    jump_comparison_figure,
    png_bytes,
    recorded_path,
    sample_pose,
)


def test_sample_pose_is_the_middle_of_every_range(arm: Arm) -> None:
    """The chain is drawn equally far from both limits of each joint (at 0 if unlimited)."""
    q = sample_pose(arm.spec)
    for value, joint in zip(q, arm.spec.joints, strict=True):
        if joint.range is None:
            assert value == 0.0
        else:
            lo, hi = joint.range
            assert lo <= value <= hi
            assert abs((value - lo) - (hi - value)) <= 4 * np.finfo(float).eps * max(
                abs(lo), abs(hi)
            )


def test_chain_plot_ends_on_mujocos_end_effector(arm: Arm) -> None:
    """The ikpy chain drawn at the sample pose ends where MuJoCo puts the end effector."""
    q = sample_pose(arm.spec)
    fig = chain_figure(arm, q)
    (ax,) = fig.axes
    (chain,) = [line for line in ax.get_lines() if line.get_label() == arm.spec.model]
    xs, ys, zs = chain.get_data_3d()
    tip = np.array([xs[-1], ys[-1], zs[-1]])
    assert np.linalg.norm(tip - arm.mujoco.position(q)) <= FK_POSITION_M
    # Equal scale on the three axes, so the drawing shows true lengths and angles.
    limits = (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())
    spans = [high - low for low, high in limits]
    np.testing.assert_allclose(spans, spans[0], rtol=1e-12)


def test_the_jump_plot_draws_every_method_per_hinge_and_names_its_largest_step(arm: Arm) -> None:
    """A panel per hinge, a line per method in degrees; each legend entry its largest step."""
    rng = np.random.default_rng(8)
    series = [(name, rng.uniform(-1.0, 1.0, (7, arm.spec.n_joints))) for name in ("a", "b")]
    fig = jump_comparison_figure(arm.spec, series, "a path")
    axes = fig.axes
    assert len(axes) == sum(j.type is JointType.HINGE for j in arm.spec.joints)
    for name, q in series:
        degrees = np.degrees(q)
        norms = np.linalg.norm(np.diff(degrees, axis=0), axis=1)
        step = int(np.argmax(norms))
        label = f"{name}: largest step {norms[step]:.1f} deg ({step} -> {step + 1})"
        for column, ax in enumerate(axes):
            line = [ln for ln in ax.get_lines() if ln.get_label() == label]
            assert len(line) == 1, [ln.get_label() for ln in ax.get_lines()]
            np.testing.assert_allclose(line[0].get_ydata(), degrees[:, column], rtol=1e-15)


def test_figures_render_as_png_of_their_size_and_leave_pyplot_alone(arm: Arm) -> None:
    """The bytes are a PNG of figsize x dpi pixels; no figure is registered with pyplot."""
    before = plt.get_fignums()
    fig = chain_figure(arm, sample_pose(arm.spec))
    data = png_bytes(fig)
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    width, height = struct.unpack(">II", data[16:24])
    assert (width, height) == tuple(round(DPI * v) for v in fig.get_size_inches())
    assert plt.get_fignums() == before


def test_recorded_path_is_the_first_well_formed_one() -> None:
    """Malformed or wrong-width path properties are skipped (a plot is not a check)."""
    good = [[0.0, 0.1], [0.2, 0.3]]

    def check(value: str) -> Check:
        return Check("tests.t", "test_path", Outcome.PASSED, 0.0, ((JUMP_PATH_PROPERTY, value),))

    checks = [
        Check("tests.t", "test_other", Outcome.PASSED, 0.0),
        check("not json"),
        check(json.dumps([[0.0, 0.1, 0.2]])),
        check(json.dumps([])),
        check(json.dumps(good)),
    ]
    np.testing.assert_array_equal(recorded_path(checks, 2), good)
    assert recorded_path(checks[:4], 2) is None
