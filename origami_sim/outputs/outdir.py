"""Output folders that are complete or absent: staging, locking and clean-up.

A run writes into a hidden staging folder ``.NAME.partial-PID`` beside its target and renames
it into place when every file is complete. Before any work:

* the target is checked: it must be new or an empty folder that can be replaced (a symbolic
  link is followed, and the staging folder is made beside the folder it points to; a dangling
  link, a file, a non-empty folder or an empty folder that cannot be moved are refused);
* it is claimed with a lock file ``.NAME.lock`` (created exclusively, holding the PID), so a
  second run aimed at the same target stops with a clean error instead of losing its work;
* staging folders and locks left by runs that died (their PID is gone) are swept away and
  reported.

On failure or interruption :meth:`OutputFolder.abort` removes the staging folder, the lock and
any parent folders this run created, and leaves an empty target folder as it found it.
"""

from __future__ import annotations

import os
import re
import secrets
import shutil
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

from origami_sim.errors import OrigamiError

_STAGE = re.compile(r"^\.(?P<name>.+)\.partial-(?P<pid>\d+)$")
_LOCK = re.compile(r"^\.(?P<name>.+)\.lock$")
_LOCK_TMP = re.compile(r"^\.(?P<name>.+)\.lock\.(?P<pid>\d+)\.tmp$")


def default_name(prefix: str) -> str:
    """``PREFIX-YYYYmmdd-HHMMSS-XXXXXX``: a timestamp and 6 random hex digits, so runs started
    in the same second (or on several machines sharing a folder) never collide."""
    return f"{prefix}-{datetime.now().strftime('%Y%m%d-%H%M%S')}-{secrets.token_hex(3)}"


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # somebody else's live process
        return True
    return True


def sweep_stale(parent: Path) -> list[Path]:
    """Remove staging folders and locks in ``parent`` whose process is gone; return them."""
    removed: list[Path] = []
    if not parent.is_dir():
        return removed
    for p in parent.iterdir():
        stage, half = _STAGE.match(p.name), _LOCK_TMP.match(p.name)
        if stage and p.is_dir() and not p.is_symlink() and not _alive(int(stage["pid"])):
            shutil.rmtree(p, ignore_errors=True)
            removed.append(p)
        elif half and p.is_file() and not _alive(int(half["pid"])):  # a lock half made
            p.unlink(missing_ok=True)
            removed.append(p)
        elif _LOCK.match(p.name) and p.is_file():
            try:
                text = p.read_text().strip()
                pid = int(text) if text else 0
            except (OSError, ValueError):
                continue
            # An empty lock names no process: its writer died before writing (older
            # versions created the lock before writing it; _create_lock never leaves one).
            if pid <= 0 or not _alive(pid):
                p.unlink(missing_ok=True)
                removed.append(p)
    return removed


def _create_lock(lock: Path) -> None:
    """Create ``lock`` holding this process's PID, atomically: the PID is written to a file
    of its own first and hard-linked into place (FileExistsError if the lock exists), so a
    lock never exists empty, whenever its writer is killed."""
    tmp = lock.with_name(f"{lock.name}.{os.getpid()}.tmp")
    tmp.write_text(str(os.getpid()))
    try:
        os.link(tmp, lock)
    finally:
        tmp.unlink(missing_ok=True)


@dataclass
class OutputFolder:
    """A claimed output target (see the module docstring).

    Attributes:
        out: the target as the user named it.
        real: where the files end up (``out`` with symbolic links followed).
        stage: the staging folder, beside ``real``.
        lock: the lock file, beside ``real``.
        swept: stale staging folders and locks removed while claiming.
    """

    out: Path
    real: Path
    stage: Path
    lock: Path
    swept: list[Path] = field(default_factory=list)
    _made: list[Path] = field(default_factory=list)
    _replace_empty: bool = False
    _done: bool = False

    @staticmethod
    def claim(out: Path) -> OutputFolder:
        """Check ``out``, lock it and make the staging folder; OrigamiError if it can't be."""
        what = f"--out {out}"
        if out.is_symlink():
            target = Path(os.path.realpath(out))
            if not target.exists():
                raise OrigamiError(
                    f"{what} is a symbolic link to {target}, which does not exist; "
                    "point it at an empty folder or remove it"
                )
            real = target
        else:
            real = Path(os.path.abspath(out))
        if real.exists() and not real.is_dir():
            raise OrigamiError(f"{what} exists and is not a folder; give a new or empty folder")
        replace_empty = False
        if real.is_dir():
            if any(real.iterdir()):
                raise OrigamiError(f"{what} already exists and is not an empty folder")
            replace_empty = True
        parent = real.parent
        made: list[Path] = []
        try:
            missing = []
            p = parent
            while not p.exists():
                missing.append(p)
                p = p.parent
            parent.mkdir(parents=True, exist_ok=True)
            made = list(reversed(missing))
        except OSError as e:
            raise OrigamiError(f"{what} cannot be written: {e.strerror or e}") from None
        swept = sweep_stale(parent)
        lock = parent / f".{real.name}.lock"
        try:
            _create_lock(lock)
        except FileExistsError:
            try:
                pid = lock.read_text().strip()
            except OSError:
                pid = "?"
            _remove_made(made)
            raise OrigamiError(
                f"{what} is being written by another run (pid {pid}); wait for it or choose "
                "another --out"
            ) from None
        except OSError as e:
            _remove_made(made)
            raise OrigamiError(f"{what} cannot be written: {e.strerror or e}") from None
        stage = parent / f".{real.name}.partial-{os.getpid()}"
        folder = OutputFolder(out, real, stage, lock, swept, made, replace_empty)
        try:
            stage.mkdir()
            if replace_empty:
                # Prove now, not after the work, that the empty target can be replaced.
                probe = parent / f".{real.name}.probe-{os.getpid()}"
                os.rename(real, probe)
                os.rename(probe, real)
        except OSError as e:
            folder.abort()
            raise OrigamiError(f"{what} cannot be replaced: {e.strerror or e}") from None
        return folder

    def commit(self) -> None:
        """Rename the staging folder into place and release the lock."""
        try:
            if self._replace_empty and self.real.is_dir():
                self.real.rmdir()  # still empty: the lock kept other runs away
            os.rename(self.stage, self.real)
        except OSError as e:
            self.abort()
            raise OrigamiError(f"--out {self.out} cannot be written: {e.strerror or e}") from None
        self._done = True
        self.lock.unlink(missing_ok=True)

    def abort(self) -> None:
        """Remove what this run made: staging folder, lock, parents it created."""
        if self._done:
            return
        shutil.rmtree(self.stage, ignore_errors=True)
        self.lock.unlink(missing_ok=True)
        _remove_made(self._made)
        self._done = True


def _remove_made(made: list[Path]) -> None:
    """Remove the folders a run created (deepest first), where they are still empty."""
    for p in sorted(made, key=lambda q: len(q.parts), reverse=True):
        try:
            p.rmdir()
        except OSError:
            pass
