"""The machine a benchmark ran on: collected into pytest-benchmark's JSON, read back for reports.

pytest-benchmark records the CPU (via py-cpuinfo) and Python; :func:`collect_machine_info` adds
what decides the speed of this suite's code - numpy and the BLAS it was built against, the
ikpy / MuJoCo / scipy versions - and the load average when the run started (the machine is
shared, so a busy start explains noisy figures).
"""

from __future__ import annotations

import os
import platform
from dataclasses import dataclass
from importlib import metadata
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
        cores: logical CPUs available to the process, or None when not recorded.
        python: Python implementation and version.
        system: operating system and architecture.
        blas: BLAS numpy was built against.
        versions: package -> version (numpy, scipy, ikpy, mujoco, pytest-benchmark, and the
            peers pin, mink, daqp).
        load_average: 1-minute load average when the run started, or None.
    """

    cpu: str
    cores: int | None
    python: str
    system: str
    blas: str
    versions: dict[str, str]
    load_average: float | None

    def version(self, package: str) -> str:
        """The recorded version of a package, or "unknown"."""
        return self.versions.get(package, UNKNOWN)


def collect_machine_info() -> dict[str, Any]:
    """This machine's additions to pytest-benchmark's ``machine_info`` (JSON-ready)."""
    return {
        "cpu": _cpu_model(),
        "cores": len(os.sched_getaffinity(0))
        if hasattr(os, "sched_getaffinity")
        else os.cpu_count(),
        "python": f"{platform.python_implementation()} {platform.python_version()}",
        "system": f"{platform.system()} {platform.release()} {platform.machine()}",
        "blas": _numpy_blas(),
        "versions": {name: installed_version(name) for name in _PACKAGES},
        "load_average": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
    }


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
    load = ours.get("load_average")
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
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or UNKNOWN


def _numpy_blas() -> str:
    """The BLAS numpy was built against, from its build configuration (numpy >= 1.25)."""
    try:
        config = np.show_config(mode="dicts")
        blas = config["Build Dependencies"]["blas"]
    except (TypeError, KeyError):
        return UNKNOWN
    return f"{blas.get('name', UNKNOWN)} {blas.get('version', '')}".strip()
