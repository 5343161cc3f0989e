"""An arm through its repository's history: at a revision against today, or commit by commit.

An arm is tracked by repository-relative paths (:class:`TrackedArm`), so it is found again in
any tree, a revision's snapshot (:class:`~arm_kinematics_gate.model.revisions.Snapshot`) or the
work tree: where the tree holds the arm's reviewed spec file, the arm is that spec's (the MJCF
and end effector it names there); where it does not (a revision before ``kinematics init``),
the MJCF and end effector the spec names today. Each side is compiled from its own tree alone.
:func:`diff_revision` compares every arm configured at a revision or today (an arm on one side
only is added or removed); :func:`kinematic_log` walks a range commit by commit and keeps the
commits that changed the kinematics.
"""

from __future__ import annotations

import functools
import hashlib
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.config import ArmConfig, read_pyproject
from arm_kinematics_gate.errors import KinematicsError
from arm_kinematics_gate.model.arm_diff import ArmDiff, Side, compare_arm, regenerated
from arm_kinematics_gate.model.revisions import Commit, Repository, Snapshot
from arm_kinematics_gate.model.spec_file import read_spec_file


@dataclass(frozen=True)
class TrackedArm:
    """An arm named by paths relative to the repository's top folder.

    Attributes:
        config: the arm as configured, its paths repository-relative.
        fallback: the MJCF (repository-relative) and end effector its spec names today: the
            arm in a tree without the spec file; None when there is no such spec today.
    """

    config: ArmConfig
    fallback: tuple[Path, str] | None = None

    @classmethod
    def of(cls, repo: Repository, config: ArmConfig) -> TrackedArm:
        """The arm a configuration of today's work tree names (paths as the user wrote them)."""
        fallback = None
        if config.spec is not None and config.spec.is_file():
            try:
                today = read_spec_file(config.spec)
            except KinematicsError:
                today = None  # it fails as the arm today, with its own message
            if today is not None and today.mjcf is not None:
                fallback = (Path(repo.relative(today.mjcf)), today.spec.end_effector)
        return cls(_moved(config, lambda p: Path(repo.relative(p))), fallback)

    def side(self, tree: Path, label: Callable[[Path], str]) -> Side | None:
        """The arm compiled from ``tree``'s files, or None when the tree has no such arm.

        Args:
            tree: the top folder of a work tree or snapshot.
            label: how text names a file of that tree.

        Raises:
            KinematicsError: its spec file is there but the arm does not load.
        """
        config = self._config_in(tree)
        if config is None:
            return None
        arm = Arm.configured(config)
        model = _fingerprint(arm.model)
        if arm.reviewed is None:
            return Side(label(arm.mjcf), arm.spec, model=model)
        return Side(label(arm.mjcf), arm.spec, arm.reviewed.spec, label(arm.reviewed.path), model)

    def _config_in(self, tree: Path) -> ArmConfig | None:
        c = self.config
        if c.spec is not None and (tree / c.spec).is_file():
            return _moved(c, lambda p: tree / p)
        mjcf, end_effector = c.mjcf, c.end_effector
        if self.fallback is not None:
            mjcf, end_effector = mjcf or self.fallback[0], end_effector or self.fallback[1]
        if mjcf is None or end_effector is None or not (tree / mjcf).is_file():
            return None
        return ArmConfig(None, tree / mjcf, end_effector, c.name)


def _fingerprint(model: mujoco.MjModel) -> str:
    """A digest of the whole compiled model: equal models, equal digests."""
    buffer = np.zeros(mujoco.mj_sizeModel(model), np.uint8)
    mujoco.mj_saveModel(model, None, buffer)
    return hashlib.sha256(buffer.tobytes()).hexdigest()


def _moved(config: ArmConfig, move: Callable[[Path], Path]) -> ArmConfig:
    """``config`` with its paths moved by ``move``."""
    spec = None if config.spec is None else move(config.spec)
    mjcf = None if config.mjcf is None else move(config.mjcf)
    return replace(config, spec=spec, mjcf=mjcf)


@dataclass(frozen=True)
class RevisionDiff:
    """Every arm at a revision against the work tree.

    Attributes:
        rev: the revision, as given.
        commit: its full commit hash.
        arms: one change per arm, today's arms first.
    """

    rev: str
    commit: str
    arms: tuple[ArmDiff, ...]

    @property
    def changed(self) -> bool:
        """Whether any arm changed kinematically (or was added or removed)."""
        return any(d.changed for d in self.arms)


def diff_revision(
    repo: Repository, rev: str, today: Sequence[ArmConfig], pyproject: Path | None
) -> RevisionDiff:
    """Every arm at revision ``rev`` against the work tree.

    Args:
        repo: the repository.
        rev: the revision (anything :meth:`Repository.commit` takes).
        today: the arms of the work tree (paths relative to the current folder).
        pyproject: the ``pyproject.toml`` whose arms at ``rev`` join today's (an arm listed
            on one side only is added or removed), or None to compare ``today``'s alone.

    Raises:
        RevisionError: ``rev`` names no commit.
        KinematicsError: an arm does not load, at ``rev`` (its files named ``rev:path``) or
            today.
    """
    commit = repo.commit(rev)
    arms = [TrackedArm.of(repo, config) for config in today]
    with Snapshot(repo) as snapshot:
        tree = snapshot.checkout(commit, rev)
        with snapshot.naming():
            if pyproject is not None:  # the arms only the revision lists: removed since
                specs = {arm.config.spec for arm in arms}
                listed = read_pyproject(tree / repo.relative(pyproject))
                moved = (_moved(c, lambda p: p.relative_to(tree)) for c in listed)
                arms += [TrackedArm(c) for c in moved if c.spec not in specs]
            diffs = tuple(
                compare_arm(
                    arm.config.name,
                    arm.side(tree, lambda p: snapshot.name(os.path.normpath(p))),
                    arm.side(repo.root, os.path.relpath),  # today's files: as the user names them
                )
                for arm in arms
            )
    return RevisionDiff(rev, commit, diffs)


@dataclass(frozen=True)
class LogEntry:
    """A commit that changed an arm's kinematics, or after which it no longer loads.

    Attributes:
        commit: the commit.
        diff: the arm's change in it (against the arm as it last loaded), or None.
        problem: why the arm does not load after it, or None.
    """

    commit: Commit
    diff: ArmDiff | None
    problem: str | None = None


@dataclass(frozen=True)
class ArmHistory:
    """An arm's kinematic history over a range of commits.

    Attributes:
        arm: the arm's short name.
        rev_range: the range, as given.
        commits: how many non-merge commits the range holds.
        entries: the commits that changed the kinematics, oldest first.
        touched: the other commits that changed the arm's compiled model (looks, dynamics,
            asset files) or its reviewed spec, not its kinematics.
        regenerated: those of them that regenerated the reviewed spec (the review of an
            earlier change).
    """

    arm: str
    rev_range: str
    commits: int
    entries: tuple[LogEntry, ...]
    touched: tuple[Commit, ...]
    regenerated: tuple[Commit, ...]


def kinematic_log(
    repo: Repository, arms: Sequence[TrackedArm], rev_range: str
) -> tuple[ArmHistory, ...]:
    """The commits of ``rev_range`` that changed each arm's kinematics, oldest first.

    Each commit's arms are compiled from that commit's tree (one snapshot, moved from commit to
    commit) and compared with each arm as it last loaded before it (its first parent's, unless
    that did not load). A commit after which an arm does not load is an entry too, once.

    Raises:
        RevisionError: the range names no commits git knows.
    """
    commits = repo.commits(rev_range)
    with Snapshot(repo) as snapshot:

        @functools.cache  # each commit's arms compiled once
        def sides(commit: str | None) -> tuple[Side | str | None, ...]:
            """Each arm at ``commit`` (None: absent there, or no commit); a text: why it fails."""
            if commit is None:
                return (None,) * len(arms)
            # A log entry names its commit: the files go by their paths alone.
            tree = snapshot.checkout(commit, "")
            return tuple(_side(snapshot, arm, tree) for arm in arms)

        steps = [(commit, sides(commit.parent), sides(commit.hash)) for commit in commits]
    return tuple(
        _walk(arm.config.name, [(c, old[k], new[k]) for c, old, new in steps], rev_range)
        for k, arm in enumerate(arms)
    )


def _walk(
    name: str, steps: Sequence[tuple[Commit, Side | str | None, Side | str | None]], rev_range: str
) -> ArmHistory:
    """One arm's history: each step a commit, the arm at its parent and after it (as ``sides``)."""
    entries: list[LogEntry] = []
    quiet: list[tuple[Commit, Side, Side]] = []  # no kinematic change
    loaded: dict[str | None, Side | None] = {}  # the arm as it last loaded, by commit
    for commit, before, after in steps:
        base = loaded.setdefault(commit.parent, None if isinstance(before, str) else before)
        if isinstance(after, str):
            loaded[commit.hash] = base
            if after != before:
                entries.append(LogEntry(commit, None, after))
            continue
        loaded[commit.hash] = after
        if base is None and after is None:
            continue
        diff = compare_arm(name, base, after)
        if diff.changed:
            entries.append(LogEntry(commit, diff))
        elif base is not None and after is not None:  # unchanged: on both sides
            quiet.append((commit, base, after))
    return ArmHistory(
        name,
        rev_range,
        len(steps),
        tuple(entries),
        tuple(c for c, a, b in quiet if a.model != b.model or regenerated(a, b)),
        tuple(c for c, old, new in quiet if regenerated(old, new)),
    )


def _side(snapshot: Snapshot, arm: TrackedArm, tree: Path) -> Side | str | None:
    """The arm compiled from ``tree`` of ``snapshot``, or why it does not load."""
    try:
        with snapshot.naming():
            return arm.side(tree, lambda p: snapshot.name(str(p)))
    except KinematicsError as exc:
        return str(exc)
