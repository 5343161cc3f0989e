"""The machine a benchmark ran on: collected into pytest-benchmark's JSON, read back for reports.

pytest-benchmark records the CPU (via py-cpuinfo) and Python; :func:`collect_machine_info` adds
what decides the speed of this suite's code - numpy and the BLAS it was built against, the
ikpy / MuJoCo / scipy versions - the CPU frequency scaling where Linux exposes it, and the load
average when the run started (the suite's conftest adds the load when it ended), so that
``bench compare`` can say when two runs differ in what matters or ran on a busy machine.
"""

from __future__ import annotations

import os
import platform
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

# The key under pytest-benchmark's ``machine_info`` that holds this suite's additions.
MACHINE_KEY = "kinematics"
# The optional peers ("not installed" without the extra [peers]) are recorded too.
_PACKAGES = ("numpy", "scipy", "ikpy", "mujoco", "pytest-benchmark", "pin", "mink", "daqp")
UNKNOWN = "unknown"


@dataclass(frozen=True)
class MachineInfo:
    """What a run's timings depend on, as report strings.

    Attributes:
        cpu: CPU model.
        cores: the machine's logical CPUs, or None when not recorded.
        python: Python implementation and version.
        system: operating system and architecture.
        blas: BLAS numpy was built against.
        versions: package -> version (numpy, scipy, ikpy, mujoco, pytest-benchmark, and the
            peers pin, mink, daqp).
        load_average, load_average_after: 1-minute load average when the run started and
            when it ended, or None.
        frequency: the CPU frequency scaling (governor, current and maximum clock [MHz]),
            or "unknown" where the system does not expose it (many virtual machines).
        cpus: the CPUs the run was allowed to use (``kinematics bench`` pins it to one), or
            None where not recorded.
    """

    cpu: str
    cores: int | None
    python: str
    system: str
    blas: str
    versions: dict[str, str]
    load_average: float | None
    load_average_after: float | None = None
    frequency: str = UNKNOWN
    cpus: tuple[int, ...] | None = None

    def version(self, package: str) -> str:
        """The recorded version of a package, or "unknown"."""
        return self.versions.get(package, UNKNOWN)


def collect_machine_info() -> dict[str, Any]:
    """This machine's additions to pytest-benchmark's ``machine_info`` (JSON-ready)."""
    return {
        "cpu": _cpu_model(),
        "cores": os.cpu_count(),
        "cpus": sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
        "python": f"{platform.python_implementation()} {platform.python_version()}",
        "system": f"{platform.system()} {platform.release()} {platform.machine()}",
        "blas": _numpy_blas(),
        "versions": {name: installed_version(name) for name in _PACKAGES},
        "frequency": _frequency(),
        "load_average": load_average(),
    }


def load_average() -> float | None:
    """The 1-minute load average, or None where the system has none."""
    return os.getloadavg()[0] if hasattr(os, "getloadavg") else None


def machine_from_json(machine_info: dict[str, Any]) -> MachineInfo:
    """The machine of a pytest-benchmark JSON's ``machine_info``.

    Runs saved without this suite's additions (another project's JSON) fall back on what
    pytest-benchmark records itself; everything else reads "unknown".
    """
    ours: dict[str, Any] = machine_info.get(MACHINE_KEY) or {}
    cpu_info: dict[str, Any] = machine_info.get("cpu") or {}

    def joined(*keys: str) -> str:
        return " ".join(str(machine_info[k]) for k in keys if k in machine_info)

    cores = ours.get("cores", cpu_info.get("count"))
    load, after = ours.get("load_average"), ours.get("load_average_after")
    return MachineInfo(
        cpu=str(
            ours.get("cpu") or cpu_info.get("brand_raw") or machine_info.get("processor") or UNKNOWN
        ),
        cores=int(cores) if isinstance(cores, int | float) else None,
        python=str(
            ours.get("python") or joined("python_implementation", "python_version") or UNKNOWN
        ),
        system=str(ours.get("system") or joined("system", "release", "machine") or UNKNOWN),
        blas=str(ours.get("blas") or UNKNOWN),
        versions={str(k): str(v) for k, v in (ours.get("versions") or {}).items()},
        load_average=float(load) if isinstance(load, int | float) else None,
        load_average_after=float(after) if isinstance(after, int | float) else None,
        frequency=str(ours.get("frequency") or UNKNOWN),
        cpus=None if ours.get("cpus") is None else tuple(int(c) for c in ours["cpus"]),
    )


def installed_version(distribution: str) -> str:
    """The installed version of a distribution, or "not installed"."""
    try:
        return metadata.version(distribution)
    except metadata.PackageNotFoundError:
        return "not installed"


def _cpu_model() -> str:
    # /proc/cpuinfo names the model on Linux; platform.processor() is often empty there.
    try:
        lines = Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines()
    except OSError:
        lines = []
    models = [line.split(":", 1)[1].strip() for line in lines if line.startswith("model name")]
    return models[0] if models else platform.processor() or UNKNOWN


def _frequency() -> str:
    # cpufreq's files, where the kernel exposes them (not inside most virtual machines).
    folder = Path("/sys/devices/system/cpu/cpu0/cpufreq")
    try:
        governor, current, maximum = (
            (folder / name).read_text(encoding="utf-8").strip()
            for name in ("scaling_governor", "scaling_cur_freq", "cpuinfo_max_freq")
        )
    except OSError:
        return UNKNOWN
    return f"governor {governor}, {int(current) // 1000} of {int(maximum) // 1000} MHz"


def _numpy_blas() -> str:
    """The BLAS numpy was built against, from its build configuration (numpy >= 1.25)."""
    try:
        config = np.show_config(mode="dicts")
        blas = config["Build Dependencies"]["blas"]
    except (TypeError, KeyError):
        return UNKNOWN
    return f"{blas.get('name', UNKNOWN)} {blas.get('version', '')}".strip()
