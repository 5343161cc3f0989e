"""The ``trajectories`` command: the wrist-jump cures measured side by side (a Markdown report)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from arm_kinematics_gate.cli.arms import add_arm_arguments, load_arm
from arm_kinematics_gate.errors import ArgumentError
from arm_kinematics_gate.files import write_atomic
from arm_kinematics_gate.model.task import find_task
from arm_kinematics_gate.status import ExitStatus
from arm_kinematics_gate.trajectory import cures
from arm_kinematics_gate.verify.plots import jump_comparison_figure, png_bytes


def add_parsers(subcommands: Any) -> None:
    """Add ``trajectories`` to the ``kinematics`` parser."""
    traj = subcommands.add_parser(
        "trajectories",
        help="measure the wrist-jump cures side by side (Markdown report)",
        description="Solve straight paths with each cure for position-only IK jumps (ikpy "
        "position/pose/regularised, seeded DLS, our continuity mode) and tabulate joint jumps, "
        "TCP errors and success. The reference path and the random-segment box default to the "
        "first path and region of the arm's task table (ARM as a spec file).",
    )
    add_arm_arguments(traj)
    traj.add_argument(
        "-o", "--output", type=Path, default="reports/trajectories.md", help="report file"
    )
    traj.add_argument(
        "--path",
        type=float,
        nargs=6,
        metavar="XYZ",
        help="start and end of the reference path [m] (default: the task table's first path)",
    )
    traj.add_argument(
        "--points",
        type=_count,
        default=5,
        help="waypoints of the coarse reference path (default 5, as the chapter's)",
    )
    traj.add_argument(
        "--box",
        type=float,
        nargs=6,
        metavar="XYZ",
        help="lower and upper corners of the random-segment box [m] (default: the task "
        "table's first region)",
    )
    traj.add_argument(
        "--segments",
        type=_count,
        default=20,
        help="random segments in the box (default 20; 0 for none)",
    )
    traj.add_argument("--rng-seed", type=int, default=0, help="seed of the segment generator")
    traj.set_defaults(handler=cmd_trajectories)


def _count(text: str) -> int:
    """A count option's value: an integer >= 0."""
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def cmd_trajectories(args: argparse.Namespace) -> int:
    """``kinematics trajectories``: the wrist-jump cures side by side."""
    arm = load_arm(args)
    table = None if arm.reviewed is None else find_task(arm.reviewed.path)
    path, box = args.path, args.box
    if path is None and table is not None and table.paths:
        path = [*table.paths[0].start, *table.paths[0].end]
    if box is None and table is not None and table.regions:
        box = [*table.regions[0].lower, *table.regions[0].upper]
    needs = [("--path", path)] + ([("--box", box)] if args.segments else [])
    if any(value is None for _, value in needs):
        missing = " and ".join(name for name, value in needs if value is None)
        raise ArgumentError(f"give {missing}: the arm's task table has none")
    assert path is not None  # checked above
    sets = cures.path_sets(
        path[:3],
        path[3:],
        args.points,
        None if box is None else (box[:3], box[3:]),
        args.segments,
        np.random.default_rng(args.rng_seed),
    )
    rows = [cures.measure(arm, method, paths) for paths in sets for method in cures.methods()]
    # The reference path as the chapter sampled it, where position-only ikpy's jump shows.
    reference = sets[0]
    figure = jump_comparison_figure(
        arm.spec, cures.compared_paths(arm, reference.paths[0]), f"the {reference.label}"
    )
    output: Path = args.output
    plot = output.with_name(f"{output.stem}-jump.png")
    write_atomic(plot, png_bytes(figure))
    write_atomic(output, cures.render_cures(arm, rows, plot=plot.name))
    print(f"wrote {output} and {plot}")
    return ExitStatus.OK
