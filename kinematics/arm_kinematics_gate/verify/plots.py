"""Figures of the reports (verify, trajectories, diff), drawn with matplotlib's Agg canvas.

Each figure gets its own ``FigureCanvasAgg``: the backend is chosen explicitly per figure, so
nothing here calls ``matplotlib.use`` or touches pyplot's global state, and importing this
module has no side effect. Drawing needs no display.
"""

from __future__ import annotations

import io
import json
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING, cast

import numpy as np
import numpy.typing as npt

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.model.effect import TcpEffect, TcpSample
from arm_kinematics_gate.model.types import JointType, KinematicSpec
from arm_kinematics_gate.verify.junit import JUMP_PATH_PROPERTY, Check

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.axes3d import Axes3D

DPI = 100


def sample_pose(spec: KinematicSpec) -> np.ndarray:
    """(n,) middle of every joint's range [rad or m]; 0 for an unlimited joint."""
    lower, upper = spec.finite_bounds()  # symmetric stand-ins for unlimited joints: middle 0
    return (lower + upper) / 2


def chain_figure(arm: Arm, q: npt.ArrayLike) -> Figure:
    """The ikpy chain drawn at joint values ``q`` (n,), with MuJoCo's end effector marked.

    The ikpy drawing (``Chain.plot``) and MuJoCo's end-effector point are independent FKs; at
    round-off agreement the marker sits on the chain's last node.
    """
    q = arm.spec.check_q(q).reshape(arm.spec.n_joints)
    fig = _new_figure(6.4, 6.4)
    ax = cast("Axes3D", fig.add_subplot(projection="3d"))
    with warnings.catch_warnings():
        # ikpy passes the chain's colour to scatter() as ``c``; matplotlib warns that an RGB
        # tuple could be read as values to colour-map. It is one colour, drawn as meant.
        warnings.filterwarnings(
            "ignore",
            message=r"\*c\* argument looks like a single numeric RGB",
            category=UserWarning,
        )
        arm.ikpy.chain.plot(arm.ikpy.to_full(q), ax)
    tcp = arm.mujoco.position(q)
    ax.scatter([tcp[0]], [tcp[1]], [tcp[2]], marker="*", s=200, color="red", label="MuJoCo TCP")
    nodes = arm.ikpy.chain.forward_kinematics(arm.ikpy.to_full(q), full_kinematics=True)
    points = np.vstack([[0.0, 0.0, 0.0], np.array(nodes)[:, :3, 3], tcp])
    # The same scale on x, y and z, so link lengths and angles look true.
    low, high = points.min(axis=0), points.max(axis=0)
    centre = (low + high) / 2
    # 10 % margin; 1 mm floor so a degenerate (single-point) drawing still has axes.
    half = 1.1 * max(float(np.max(high - low)) / 2, 1e-3)
    for set_limits, middle in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre, strict=True):
        set_limits(middle - half, middle + half)
    ax.set_box_aspect((1, 1, 1))
    degrees = ", ".join(
        f"{np.degrees(v):.0f}" if j.type is JointType.HINGE else f"{v:.3g} m"
        for v, j in zip(q, arm.spec.joints, strict=True)
    )
    ax.set_title(f"{arm.spec.model}: ikpy chain at q = ({degrees}) deg")
    ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
    ax.legend(loc="upper left")
    return fig


# Line styles of the compared methods, in compared_paths order.
STYLES = ("--", "-", ":")


def jump_comparison_figure(
    spec: KinematicSpec, series: Sequence[tuple[str, npt.ArrayLike]], path: str
) -> Figure:
    """Several methods' joint values along one path, one panel per hinge, largest steps marked.

    A step's size is the norm of its joint change (the chapter's measure); each method's
    largest step is shaded across the panels, its joints' values at both ends marked, and its
    size given in the legend.

    Args:
        spec: the chain.
        series: (label, (m, n) joint values [rad or m]) per method, as
            :func:`arm_kinematics_gate.trajectory.cures.compared_paths` gives them.
        path: what the path is, for the title.
    """
    hinges = [i for i, j in enumerate(spec.joints) if j.type is JointType.HINGE]
    columns = 2 if len(hinges) > 1 else 1
    rows = -(-len(hinges) // columns)
    fig = _new_figure(10.0, 2.2 * rows + 1.2)
    axes = [fig.add_subplot(rows, columns, k + 1) for k in range(len(hinges))]
    for (label, raw), style in zip(series, STYLES, strict=False):
        degrees = np.degrees(np.atleast_2d(spec.check_q(raw))[:, hinges])
        norms = np.linalg.norm(np.diff(degrees, axis=0), axis=1)
        k = int(np.argmax(norms))
        name = f"{label}: largest step {norms[k]:.1f} deg ({k} -> {k + 1})"
        for ax, values in zip(axes, degrees.T, strict=True):
            (line,) = ax.plot(values, style, label=name)
            ax.axvspan(k, k + 1, color=line.get_color(), alpha=0.15)
            ax.plot(np.array([k, k + 1]), values[k : k + 2], "o", color=line.get_color(), ms=3)
    for ax, index in zip(axes, hinges, strict=True):
        ax.set_title(f"{spec.joints[index].name} [deg]", fontsize="small")
        ax.grid(True, alpha=0.3)
    for ax in axes[-columns:]:
        ax.set_xlabel("waypoint")
    fig.suptitle(f"{spec.model}: joint values along {path}")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", fontsize="small")
    fig.tight_layout(rect=(0, 0.04 + 0.035 * len(series), 1, 0.97))
    return fig


def tcp_effect_figure(sample: TcpSample, effect: TcpEffect, arm: str) -> Figure:
    """Histograms of how far a change moves and turns the TCP over the sampled configurations.

    Args:
        sample: the TCP's displacement and turn per sampled configuration
            (:func:`arm_kinematics_gate.model.effect.tcp_sample`).
        effect: the change's largest effect, refined from the sample's worst (marked).
        arm: the arm's name, for the title.
    """
    fig = _new_figure(9.0, 3.6)
    panels = (
        (1000 * sample.moved, 1000 * effect.position, "TCP displacement [mm]"),
        (np.degrees(sample.turned), np.degrees(effect.rotation), "TCP turn [deg]"),
    )
    for k, (values, largest, label) in enumerate(panels):
        ax = fig.add_subplot(1, 2, k + 1)
        ax.hist(values, bins=40)
        ax.axvline(float(largest), color="C3", linestyle="--", label=f"largest {largest:.3g}")
        ax.set(xlabel=label, ylabel="configurations")
        ax.set_title(f"median {np.median(values):.3g}", fontsize="small")
        ax.legend(fontsize="small")
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"{arm}: the change's effect over {len(sample.moved)} configurations")
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return fig


def recorded_path(
    checks: Sequence[Check], n_joints: int, name: str = JUMP_PATH_PROPERTY
) -> np.ndarray | None:
    """The (m, n) joint values the first check recorded as property ``name``, or None.

    A value that is not a JSON list of n-vectors is ignored (a plot is not a check).
    """
    for check in checks:
        value = check.get(name)
        if value is None:
            continue
        try:
            q = np.asarray(json.loads(value), dtype=float)
        except (ValueError, TypeError):
            continue
        if q.ndim == 2 and q.shape[0] > 0 and q.shape[1] == n_joints:
            return q
    return None


def _new_figure(width: float, height: float) -> Figure:
    """A figure of that size [in] on its own Agg canvas.

    matplotlib is imported when a plot is drawn, not with this module: every command imports
    it, and matplotlib's import is a third of the command line's start.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def png_bytes(fig: Figure) -> bytes:
    """The figure rendered as a PNG."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()
