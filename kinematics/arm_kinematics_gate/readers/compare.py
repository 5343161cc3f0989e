"""A reader compared with MuJoCo, then its disagreement explained: the pipeline callers run.

:func:`compare` measures the reader frame by frame (:mod:`~arm_kinematics_gate.readers.measure`),
then asks :func:`known_limitation` whether a known limitation of the reader explains a
disagreement. That proof measures the reader on a rewritten arm
(:mod:`~arm_kinematics_gate.readers.limits`) and never explains again: no loop.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from arm_kinematics_gate.readers.chain import ReaderName, Reading
from arm_kinematics_gate.readers.ikpy_mjcf import IkpyMjcfReading, explain_ikpy
from arm_kinematics_gate.readers.measure import ReaderReport, measure
from arm_kinematics_gate.readers.pinocchio_reader import PinocchioReading, explain_pinocchio
from arm_kinematics_gate.readers.reference import MujocoReference


def compare(
    reading: Reading,
    reference: MujocoReference,
    q: np.ndarray,
    *,
    explain: bool = True,
) -> ReaderReport:
    """Compare a reading with MuJoCo at joint values q and explain what differs.

    Args:
        reading: the reader's arm.
        reference: MuJoCo's poses of the same arm.
        q: (N, n) joint values [rad or m], inside the joint ranges.
        explain: ask for the reader's known limitation that explains a disagreement (False:
            the comparison alone).

    Returns:
        The report (``agrees`` tells the verdict, ``note`` the reader's limitation, if any).
    """
    report = measure(reading, reference, q)
    if not explain or report.agrees:
        return report
    return replace(report, note=known_limitation(reading, report, q))


def known_limitation(reading: Reading, report: ReaderReport, q: np.ndarray) -> str | None:
    """The reader's own known limitation that explains a disagreement, proven; else None.

    ikpy's and pinocchio's MJCF readers: their known gaps found in the file, proven by a
    rewrite; pinocchio's dropped root body pose (no rewrite removes it) by the fit. A URDF
    twin's differences are the two files' own, never a reader's.

    Args:
        reading: the reader's arm.
        report: its comparison with MuJoCo.
        q: (N, n) the configurations the report compared [rad or m].
    """
    if isinstance(reading, PinocchioReading):
        root = reading.root_note(report)
        if root is not None or reading.reader is not ReaderName.PINOCCHIO_MJCF:
            return root
        found = explain_pinocchio(reading.arm, q)
    elif isinstance(reading, IkpyMjcfReading):
        found = explain_ikpy(reading.arm, q)
    else:
        return None
    return None if found is None else found.text()
