"""The reference workload timed next to every benchmark row, which cancels the machine.

A row's time over the reference measured just before and just after it is a figure of the
code, not of the machine: a slower CPU, a lower clock or a busier machine slows both. The
reference is fixed code that no commit of this project changes: three kernels, one per kind
of work the rows do, each about 0.3 ms, timed interleaved (mujoco, numpy, python, mujoco,
...) so that a change of load in the middle of a measurement reaches all three:

- ``mujoco``: 300 ``mj_kinematics`` calls on a built-in six-joint chain (compiled C);
- ``numpy``: 5 products and sines of a stack of 200 4x4 matrices (small-array numpy);
- ``python``: a 5,000-step integer loop (the interpreter).

The reference time of a row is the geometric mean of the three kernels' 10th percentiles
(:data:`KERNEL_PERCENTILE`), so no one kind of work decides it. Like the rows
(:class:`~arm_kinematics_gate.bench.runner.Timing`), the kernels are timed by the process's
CPU time. ``docs/commands.md`` gives the measurements
behind the choice.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from enum import StrEnum

import mujoco
import numpy as np

# Six hinges alternating axes, as an industrial arm's: the kinematics kernel's work.
_CHAIN_XML = """<mujoco><worldbody>
<body><joint axis="0 0 1"/><geom size=".05"/>
<body pos="0 0 .3"><joint axis="0 1 0"/><geom size=".05"/>
<body pos="0 0 .3"><joint axis="0 1 0"/><geom size=".05"/>
<body pos="0 0 .3"><joint axis="1 0 0"/><geom size=".05"/>
<body pos="0 0 .1"><joint axis="0 1 0"/><geom size=".05"/>
<body pos="0 0 .1"><joint axis="1 0 0"/><geom size=".05"/>
</body></body></body></body></body></body></worldbody></mujoco>"""

# Each kernel this many times before a row and as many after it: 40 times of ~0.3 ms per
# kernel, row and pass (2.9 s a pass of 81 rows). With 10, a row's reference before it and
# after it differed by 2.0-3.0 % (standard deviation over a run's rows), which made the
# figure of a row noisier than its raw time (same-commit runs: 2.6 % against 2.2 %).
REPEATS = 20
# A kernel's time next to a row is the 10th percentile of its times, as a row's time is of its
# rounds (bench.compare): interference only adds time. By the median, a pass of a run beside
# one `yes` read its reference up to 60 % high for a few rows while their rounds were not.
KERNEL_PERCENTILE = 10.0


class Kernel(StrEnum):
    """A kernel of the reference workload."""

    MUJOCO = "mujoco"
    NUMPY = "numpy"
    PYTHON = "python"


class ReferenceWorkload:
    """The three kernels, built once (the model compiled, the matrices drawn)."""

    def __init__(self) -> None:
        self._model = mujoco.MjModel.from_xml_string(_CHAIN_XML)
        self._data = mujoco.MjData(self._model)
        self._matrices = np.random.default_rng(1).standard_normal((200, 4, 4))
        self._kernels: dict[Kernel, Callable[[], object]] = {
            Kernel.MUJOCO: self._mujoco,
            Kernel.NUMPY: self._numpy,
            Kernel.PYTHON: _python,
        }

    def measure(self, repeats: int = REPEATS) -> dict[str, list[float]]:
        """Time each kernel ``repeats`` times, interleaved.

        Returns:
            kernel name -> (repeats,) times [s].
        """
        times: dict[str, list[float]] = {kernel.value: [] for kernel in Kernel}
        for _ in range(repeats):
            for kernel, run in self._kernels.items():
                start = time.process_time()
                run()
                times[kernel.value].append(time.process_time() - start)
        return times

    def _mujoco(self) -> None:
        for i in range(300):
            self._data.qpos[0] = 1e-3 * i
            mujoco.mj_kinematics(self._model, self._data)

    def _numpy(self) -> float:
        total = 0.0
        for _ in range(5):
            product = self._matrices @ self._matrices
            total += float(np.sin(product, out=product).sum())
        return total


def _python() -> int:
    total = 0
    for i in range(5_000):
        total += i * i % 7
    return total


def reference_time(samples: Mapping[str, Sequence[float]]) -> float:
    """The reference time of one row: the geometric mean of its kernels' 10th percentiles [s].

    Args:
        samples: kernel name -> times measured next to the row [s] (at least one each).
    """
    lows = [float(np.percentile(times, KERNEL_PERCENTILE)) for times in samples.values()]
    return math.exp(sum(math.log(m) for m in lows) / len(lows))
