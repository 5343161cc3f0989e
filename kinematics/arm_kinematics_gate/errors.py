"""Typed errors: every bad input raises a subclass of :class:`KinematicsError`.

Each subclass builds its own message from structured fields, naming the file, joint, site or
field at fault and, where there is a finite set of valid choices, listing them (in the spirit
of mink's ``InvalidFrame``). The CLI prints ``str(error)`` as one line and exits with status 2.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path


def listed(names: Iterable[str]) -> str:
    """Valid names for a message: sorted, each quoted, ``(none)`` when there are none."""
    unique = sorted({str(name) for name in names})
    return ", ".join(map(repr, unique)) if unique else "(none)"


def _in_file(source: str | Path | None) -> str:
    """`` (in 'FILE')`` for a message, or nothing."""
    return "" if source is None else f" (in {str(source)!r})"


class KinematicsError(Exception):
    """Root of every error this package raises on bad input."""


class ModelLoadError(KinematicsError):
    """An MJCF file could not be read or compiled by MuJoCo."""

    def __init__(self, path: str | Path, reason: str) -> None:
        super().__init__(f"cannot load MJCF {str(path)!r}: {' '.join(reason.split())}")


class UnknownEndEffectorError(KinematicsError):
    """The requested end effector is neither a site nor a body of the model."""

    def __init__(
        self,
        name: str,
        sites: Iterable[str],
        bodies: Iterable[str],
        source: str | Path | None = None,
    ) -> None:
        super().__init__(
            f"unknown end effector {name!r}; sites: {listed(sites)}; "
            f"bodies: {listed(bodies)}{_in_file(source)}"
        )


class AmbiguousEndEffectorError(KinematicsError):
    """The end-effector name is both a site and a body; the caller must say which."""

    def __init__(self, name: str) -> None:
        super().__init__(
            f"end effector {name!r} is both a site and a body; write 'site:{name}' or 'body:{name}'"
        )


class UnsupportedChainError(KinematicsError):
    """The path from the world to the end effector holds something a serial chain cannot."""

    def __init__(
        self, what: str, supported: Iterable[str] = (), source: str | Path | None = None
    ) -> None:
        supported = list(supported)
        tail = f"; supported: {listed(supported)}" if supported else ""
        super().__init__(f"cannot build a serial chain: {what}{tail}{_in_file(source)}")


class FileFormatError(KinematicsError):
    """A file of this package's formats is unreadable, malformed, lacks a field or has a wrong one.

    Subclasses name the kind of file in ``kind``; the message names the file and where in it.
    """

    kind = "file"

    def __init__(self, source: str | Path, where: str, problem: str) -> None:
        self.source = str(source)
        self.where = where
        self.problem = problem
        super().__init__(f"bad {self.kind} {self.source!r} at {where}: {problem}")


class SpecFormatError(FileFormatError):
    """A kinematic spec file is unreadable, malformed, lacks a field or has a wrong type."""

    kind = "kinematic spec"


class ConfigError(FileFormatError):
    """The ``[tool.kinematics]`` table of a repository's ``pyproject.toml`` is malformed."""

    kind = "kinematics configuration"


class TaskFormatError(FileFormatError):
    """An arm's task table is unreadable, malformed, lacks a field or has a wrong value."""

    kind = "task table"


class ArgumentError(KinematicsError):
    """A command line (or the pytest options) names no whole arm, or mixes what does not mix."""


class InvalidValueError(KinematicsError):
    """A named parameter or option has a value outside its valid range.

    Attributes:
        parameter: the parameter's name.
    """

    def __init__(
        self, parameter: str, value: object, requirement: str, *, owner: str | None = None
    ) -> None:
        self.parameter = parameter
        prefix = "" if owner is None else f"{owner}: "
        super().__init__(f"{prefix}{parameter}={value!r} is invalid, {requirement}")


class JointVectorError(KinematicsError):
    """A joint vector has the wrong shape, a non-finite entry or an entry outside its range."""

    def __init__(self, problem: str, joint_names: Iterable[str]) -> None:
        names = list(joint_names)
        super().__init__(
            f"bad joint vector: {problem}; the chain's {len(names)} joints in order: "
            f"{', '.join(names)}"
        )


class SpecMismatchError(KinematicsError):
    """A spec does not describe the model it is used with (another arm, or an edited one)."""

    def __init__(self, spec_model: str, model: str, problem: str) -> None:
        super().__init__(
            f"spec of model {spec_model!r} does not fit MuJoCo model {model!r}: {problem}"
        )


class TargetError(KinematicsError):
    """An IK target has the wrong shape, non-finite values or an improper rotation."""

    def __init__(self, problem: str) -> None:
        super().__init__(
            f"bad IK target: {problem}; expected a position (3,) [m], a pose (4, 4) or a "
            "Target(position, rotation)"
        )


class SolverParameterError(InvalidValueError):
    """A solver parameter is outside its valid range."""

    def __init__(self, solver: str, parameter: str, value: object, requirement: str) -> None:
        super().__init__(parameter, value, requirement, owner=f"solver {str(solver)!r}")


class UnknownSolverError(KinematicsError):
    """No solver has the requested name."""

    def __init__(self, name: str, valid: Iterable[str]) -> None:
        super().__init__(f"unknown solver {name!r}; solvers: {listed(valid)}")


class SolverUnavailableError(KinematicsError):
    """A peer solver's package (an optional extra) is not installed."""

    def __init__(self, solver: str, package: str, extra: str) -> None:
        super().__init__(
            f"solver {str(solver)!r} needs {package!r}, which is not installed: "
            f"pip install 'arm-kinematics-gate[{extra}]'"
        )


class PeerModelError(KinematicsError):
    """A peer solver's own model of the arm does not match MuJoCo's."""

    def __init__(self, solver: str, source: str | Path, problem: str) -> None:
        super().__init__(
            f"solver {str(solver)!r} cannot model the arm{_in_file(source)}: {problem}"
        )


class OutputError(KinematicsError):
    """A report, plot or spec file cannot be written."""

    def __init__(self, path: str | Path, reason: str) -> None:
        super().__init__(f"cannot write {str(path)!r}: {' '.join(reason.split())}")


class SuiteRunError(KinematicsError):
    """``kinematics verify`` could not run the test suite or read its results."""

    def __init__(self, problem: str) -> None:
        super().__init__(f"cannot run the verification suite: {' '.join(problem.split())}")


class BenchmarkRunError(KinematicsError):
    """A benchmark run named by the user matches no saved run, or more than one."""

    def __init__(self, ref: str, problem: str, candidates: Iterable[str]) -> None:
        self.candidates = list(candidates)
        super().__init__(f"benchmark run {ref!r}: {problem}: {listed(self.candidates)}")


class BenchmarkFileError(KinematicsError):
    """A benchmark results file or the benchmark suite is missing, unreadable or malformed."""

    def __init__(self, path: str | Path, problem: str) -> None:
        super().__init__(f"benchmark file {str(path)!r}: {problem}")


class ParameterError(InvalidValueError):
    """A parameter of a check, path or report is outside its valid range."""


class BenchmarkOptionError(InvalidValueError):
    """A benchmark option (regression threshold, run name) has an invalid value."""


class ExistingSpecError(KinematicsError):
    """``kinematics init`` would overwrite a reviewed spec file."""

    def __init__(self, path: str | Path) -> None:
        super().__init__(
            f"spec {str(path)!r} exists already and a reviewed spec is never overwritten: "
            "run pytest to see what changed, or pass --force to regenerate it (then review "
            "the diff before committing)"
        )


class RegionNotFoundError(KinematicsError):
    """No well-conditioned region for the jump check could be found on an arm."""

    def __init__(self, arm: str, tried: str) -> None:
        super().__init__(f"no well-conditioned jump region for arm {arm}: {tried}")


class NoStraightSegmentsError(RegionNotFoundError):
    """An arm's tool cannot follow straight segments in a box: no region can be found or declared.

    Its tool moves on a curved surface, or in a plane oblique to the world axes.
    """


class ReaderMismatchError(KinematicsError):
    """An independent reader's chain cannot be matched to MuJoCo's (a joint it does not have)."""

    def __init__(
        self, reader: str, source: str | Path, problem: str, valid: Iterable[str] = ()
    ) -> None:
        self.problem = problem
        valid = list(valid)
        tail = f"; its joints and links: {listed(valid)}" if valid else ""
        super().__init__(f"{reader!s} reading of {str(source)!r}: {problem}{tail}")


class UrdfError(KinematicsError):
    """A URDF twin is missing, unreadable, or has no chain to the named tip link."""

    def __init__(self, path: str | Path, problem: str, valid: Iterable[str] | None = None) -> None:
        tail = "" if valid is None else f"; links: {listed(valid)}"
        super().__init__(f"URDF {str(path)!r}: {problem}{tail}")


class NoDecompositionError(KinematicsError):
    """An arm has no known closed-form IK decomposition (the ``analytic`` solver refuses it)."""

    def __init__(self, model: str, family: str, hint: str) -> None:
        super().__init__(
            f"no known analytic IK decomposition for arm {model!r}: kinematic family {family}; "
            f"{hint}"
        )


class RevisionError(KinematicsError):
    """A git repository, revision or path at a revision that a command names is not there.

    Attributes:
        subject: what was looked for: a folder, a revision or ``REV:path``.
        problem: what is wrong with it.
        valid: the choices there are (branches and tags, the files of a folder), when listed.
    """

    def __init__(
        self, subject: str, problem: str, valid: Iterable[str] = (), kind: str = ""
    ) -> None:
        self.subject = subject
        self.problem = " ".join(problem.split())
        self.valid = list(valid)
        tail = f"; {kind}: {listed(self.valid)}" if kind else ""
        super().__init__(f"{subject}: {self.problem}{tail}")
