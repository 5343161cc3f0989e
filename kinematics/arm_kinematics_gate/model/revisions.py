"""Git revisions of the repository an arm lives in: the commits of a range, a revision's files.

``kinematics diff --rev`` and ``kinematics log`` compile an arm as it was at a revision: its
MJCF, every file it includes, its meshes and other assets, and its reviewed spec, all as they
were there, never today's. A :class:`Snapshot` holds a revision's whole tree in a temporary
folder, written through an index of its own (``git read-tree -u``): the repository is left as
it is (no worktree registered, its index untouched), checkout filters apply as in any checkout
(``git archive`` would drop ``export-ignore`` files), and moving the snapshot to another
revision rewrites only the files that differ, so a walk through a history costs one small
update per commit. Bad input (no repository, an unknown revision, a path absent there) raises
:class:`~arm_kinematics_gate.errors.RevisionError`.
"""

from __future__ import annotations

import contextlib
import os
import posixpath
import subprocess
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from arm_kinematics_gate.errors import KinematicsError, RevisionError

# The fields of one commit in `git log` output (each commit ends in a NUL with -z).
_FIELD = "\x1f"
# At most this many branches and tags are listed for an unknown revision (newest first).
_REFS_LISTED = 20


@dataclass(frozen=True)
class Commit:
    """One commit of a range.

    Attributes:
        hash: its full hash.
        parent: its first parent's hash, or None for a root commit.
        date: its author date, ``YYYY-MM-DD``.
        subject: the first line of its message.
    """

    hash: str
    parent: str | None
    date: str
    subject: str

    @property
    def short(self) -> str:
        """The abbreviated hash text names the commit by."""
        return self.hash[:10]


def _first_line(text: str) -> str:
    return next((line for line in text.splitlines() if line.strip()), "").removeprefix("fatal: ")


@dataclass(frozen=True)
class Repository:
    """A git repository with a work tree.

    Attributes:
        root: its top folder, resolved.
    """

    root: Path

    @classmethod
    def containing(cls, folder: str | Path = ".") -> Repository:
        """The repository ``folder`` is in.

        Raises:
            RevisionError: it is in none.
        """
        done = cls(Path(folder)).git("rev-parse", "--show-toplevel")
        if done.returncode != 0:
            raise RevisionError(
                str(Path(folder).resolve()),
                "not in a git repository (nor is any folder above it); comparing revisions "
                "reads the arm's history from git",
            )
        return cls(Path(done.stdout.strip()).resolve())

    def git(
        self, *args: str, env: dict[str, str] | None = None
    ) -> subprocess.CompletedProcess[str]:
        """Run ``git -C root ARGS``: git's own failures are the caller's to judge.

        Raises:
            RevisionError: git is not installed.
        """
        try:
            return subprocess.run(
                ["git", "-C", str(self.root), *args],
                capture_output=True,
                text=True,
                check=False,
                env=None if env is None else {**os.environ, **env},
            )
        except FileNotFoundError:
            raise RevisionError("git", "not installed: comparing revisions needs it") from None

    def commit(self, rev: str) -> str:
        """The full hash of the commit ``rev`` names (a hash, branch, tag, ``HEAD~2``, ...).

        Raises:
            RevisionError: it names no commit (the branches and tags are listed).
        """
        done = self.git("rev-parse", "--verify", "--quiet", "--end-of-options", f"{rev}^{{commit}}")
        if rev.startswith("-") or done.returncode != 0:
            raise self._unknown(rev, "unknown revision")
        return done.stdout.strip()

    def commits(self, rev_range: str) -> tuple[Commit, ...]:
        """The non-merge commits of a range (``A..B``, or ``B``: its history), oldest first.

        Raises:
            RevisionError: the range names no commits git knows.
        """
        done = self.git(
            *("log", "--reverse", "--topo-order", "--no-merges", "-z"),
            f"--format=%H{_FIELD}%P{_FIELD}%as{_FIELD}%s",
            *("--end-of-options", rev_range, "--"),
        )
        if rev_range.startswith("-") or done.returncode != 0:
            raise self._unknown(rev_range, _first_line(done.stderr) or "unknown revision range")
        records = (record.split(_FIELD, 3) for record in filter(None, done.stdout.split("\0")))
        return tuple(Commit(h, p.split()[0] if p else None, d, s) for h, p, d, s in records)

    def relative(self, path: str | Path) -> str:
        """A path of the work tree relative to the top folder, ``/``-separated.

        Symbolic links are followed in the folders above the file, not in the file itself
        (a tracked link names the link's path).

        Raises:
            RevisionError: the path is outside the repository.
        """
        absolute = Path(path).absolute()
        full = absolute.parent.resolve() / absolute.name
        try:
            return full.relative_to(self.root).as_posix()
        except ValueError:
            raise RevisionError(
                str(path), f"outside the git repository {str(self.root)!r}"
            ) from None

    def _unknown(self, rev: str, problem: str) -> RevisionError:
        """The error for a revision git does not know, listing the branches and tags."""
        refs = self.git(
            *("for-each-ref", f"--count={_REFS_LISTED}", "--sort=-committerdate"),
            *("--format=%(refname:short)", "refs/heads", "refs/tags"),
        ).stdout.split()
        count = self.git("rev-list", "--count", "--first-parent", "HEAD")
        if count.returncode != 0:
            problem += " (the repository has no commit yet)"
        else:
            n = int(count.stdout)
            problem += f" (HEAD has {n} commit(s) on its first-parent line: HEAD~0 to HEAD~{n - 1})"
        return RevisionError(
            f"git revision {rev!r} in {str(self.root)!r}", problem, refs, "branches and tags"
        )


class Snapshot:
    """One revision's whole tree in a temporary folder, removed on exit (a context manager).

    :meth:`checkout` fills it, or moves it to another revision. Errors raised while reading
    its files (in :meth:`naming`) name them ``REV:path``, never by the temporary folder.
    """

    def __init__(self, repo: Repository) -> None:
        self.repo = repo
        self._temp: tempfile.TemporaryDirectory[str] | None = None
        self._folder: Path | None = None
        self._commit: str | None = None
        self.label = ""

    def __enter__(self) -> Snapshot:
        self._temp = tempfile.TemporaryDirectory(prefix="kinematics-rev-")
        # Resolved once: every checkout, file and label reads it.
        self._folder = Path(self._temp.name).resolve() / "tree"
        self._folder.mkdir()
        return self

    def __exit__(self, *exc_info: object) -> None:
        if self._temp is not None:
            self._temp.cleanup()

    @property
    def folder(self) -> Path:
        """The folder holding the tree."""
        if self._folder is None:
            raise RuntimeError("a Snapshot is used inside its `with` block")
        return self._folder

    def checkout(self, commit: str, label: str) -> Path:
        """Make the folder hold ``commit``'s tree; returns the folder.

        Args:
            commit: a full commit hash (:meth:`Repository.commit`).
            label: how text names the revision (``HEAD~1``, a short hash): ``label:path``;
                "" names the files by their paths alone.

        Raises:
            RevisionError: git cannot write the tree.
        """
        if commit != self._commit:
            index = self.folder.parent / "index"
            done = self.repo.git(
                *("-c", "core.sparseCheckout=false", f"--work-tree={self.folder}"),
                *("read-tree", "-u", "--reset", commit),
                env={"GIT_INDEX_FILE": str(index)},
            )
            if done.returncode != 0:
                raise RevisionError(label, f"cannot write its files: {_first_line(done.stderr)}")
            self._commit = commit
        self.label = label
        return self.folder

    def file(self, path: str) -> Path:
        """The file at a repository-relative ``path`` in the tree.

        Raises:
            RevisionError: the tree has no such file (the files of its folder there, or of the
                nearest folder above it, are listed).
        """
        path = posixpath.normpath(path)
        if posixpath.isabs(path) or path == ".." or path.startswith("../"):
            raise RevisionError(
                f"{self.label}:{path}", "a path at a revision is relative to the repository's top"
            )
        found = self.folder / path
        if found.is_file():
            return found
        folder = posixpath.dirname(path)
        while folder and not (self.folder / folder).is_dir():
            folder = posixpath.dirname(folder)  # the nearest folder that is there
        names = [p.name + "/" * p.is_dir() for p in (self.folder / folder).iterdir()]
        where = f"files in {folder + '/' if folder else 'the top folder'} there"
        raise RevisionError(f"{self.label}:{path}", "no such file at that revision", names, where)

    def name(self, text: str) -> str:
        """``text`` with paths in the folder written ``REV:path`` (``path`` without a label)."""
        return text.replace(f"{self.folder}{os.sep}", f"{self.label}:" if self.label else "")

    @contextlib.contextmanager
    def naming(self) -> Iterator[None]:
        """Errors raised inside name the tree's files ``REV:path`` (the same error, retold)."""
        try:
            yield
        except KinematicsError as exc:
            exc.args = (self.name(str(exc)),)
            raise
