"""The TCP effect of a kinematic change, per sampled configuration and at its largest."""

from __future__ import annotations

import dataclasses

import numpy as np

from arm_kinematics_gate.model.effect import tcp_effect, tcp_sample
from arm_kinematics_gate.model.types import Frame, FrameKind, Joint, JointType, KinematicSpec

HINGE = Joint("j1", JointType.HINGE, (0.0, 0.0, 1.0), range=(-1.0, 1.0))
BASE = Frame("base", FrameKind.BODY, (0.0, 0.0, 0.1), joints=(HINGE,))
TIP = Frame("tip", FrameKind.SITE, (0.2, 0.0, 0.0))
SPEC = KinematicSpec("m", "tip", (BASE, TIP))
# Float round-off of a 0.2 m chain's pose, far below any change the gate reports.
ROUND_OFF = 1e-12


def test_a_reversed_hinge_moves_the_tcp_by_the_chord_and_turns_it_by_twice_the_angle() -> None:
    """Axis z -> -z: at q the tip is 0.4 |sin q| m away and turned by 2 |q| rad."""
    reversed_axis = dataclasses.replace(HINGE, axis=(0.0, 0.0, -1.0))
    new = dataclasses.replace(
        SPEC, frames=(dataclasses.replace(BASE, joints=(reversed_axis,)), TIP)
    )
    sample = tcp_sample(SPEC, new, samples=256, rng=np.random.default_rng(7))
    q = sample.q[:, 0]
    assert np.all((q >= -1.0) & (q <= 1.0))
    np.testing.assert_allclose(sample.moved, 0.4 * np.abs(np.sin(q)), atol=ROUND_OFF)
    np.testing.assert_allclose(sample.turned, 2 * np.abs(q), atol=ROUND_OFF)


def test_a_moved_tip_moves_every_configuration_alike_and_turns_none() -> None:
    """The site 1 mm further along its link: 1 mm everywhere, no turn."""
    new = dataclasses.replace(
        SPEC, frames=(BASE, dataclasses.replace(TIP, translation=(0.201, 0.0, 0.0)))
    )
    sample = tcp_sample(SPEC, new, samples=64, rng=np.random.default_rng(7))
    np.testing.assert_allclose(sample.moved, 1e-3, atol=ROUND_OFF)
    np.testing.assert_allclose(sample.turned, 0.0, atol=ROUND_OFF)


def test_the_largest_effect_is_refined_from_the_samples_worst_and_not_below_it() -> None:
    """The reported largest displacement and turn are at least the sample's, at its limit here."""
    reversed_axis = dataclasses.replace(HINGE, axis=(0.0, 0.0, -1.0))
    new = dataclasses.replace(
        SPEC, frames=(dataclasses.replace(BASE, joints=(reversed_axis,)), TIP)
    )
    sample, effect = tcp_sample(SPEC, new, samples=64), tcp_effect(SPEC, new, samples=64)
    assert effect.position >= sample.moved.max()
    assert effect.rotation >= sample.turned.max()
    # Both peak at the range's end, |q| = 1: the refinement finds it.
    np.testing.assert_allclose([effect.position, effect.rotation], [0.4 * np.sin(1.0), 2.0])
