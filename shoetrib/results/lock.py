"""One writer per results file: an exclusive lock beside it, holding the writer's process id.

The lock file `<results>.lock` is locked with `flock` (released by the kernel when its holder
exits or is killed, so a crash never leaves a stale lock) and holds the holder's PID, so a second
writer is refused at once with a message naming it. The lock covers the results file and its
`.tmp` copy: nobody else touches either while it is held.
"""

from __future__ import annotations

import errno
import fcntl
import os
import weakref
from pathlib import Path

from shoetrib.foundation.errors import InputError


def lock_path(results_path: Path) -> Path:
    return results_path.with_name(results_path.name + ".lock")


def _holder(descriptor: int) -> str:
    try:
        text = os.pread(descriptor, 64, 0).decode("ascii", "replace").strip()
    except OSError:
        return "unknown"
    return text if text.isdigit() else "unknown"


def _release(descriptor: int, path: Path) -> None:
    # Unlinked while still held, so a waiting writer never locks a file that is gone (see acquire).
    try:
        if os.stat(path).st_ino == os.fstat(descriptor).st_ino:
            path.unlink()
    except OSError:
        pass
    os.close(descriptor)


class ResultsLock:
    """The exclusive lock of one results file, held from `acquire` until `release` (or exit)."""

    def __init__(self, results_path: str | Path):
        self.results_path = Path(results_path)
        self.path = lock_path(self.results_path)
        self._finalizer = None

    def acquire(self) -> "ResultsLock":
        """Lock at once or raise InputError naming the process that holds the lock."""
        while True:
            try:
                descriptor = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
            except OSError as error:
                raise InputError(f"cannot create files beside the output: {error.strerror}",
                                 file=str(self.results_path), valid="an output path in a writable folder") from None
            try:
                fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as error:
                holder = _holder(descriptor)
                os.close(descriptor)
                if error.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                    raise InputError(f"results file is being written by another process (PID {holder})",
                                     file=str(self.results_path),
                                     valid="wait for it to finish, or pass -o another path") from None
                raise InputError(f"cannot lock the output: {error.strerror}", file=str(self.results_path)) from None
            try:
                same_file = os.stat(self.path).st_ino == os.fstat(descriptor).st_ino
            except FileNotFoundError:
                same_file = False
            if not same_file:  # its holder released and unlinked it between our open and flock
                os.close(descriptor)
                continue
            os.ftruncate(descriptor, 0)
            os.pwrite(descriptor, f"{os.getpid()}\n".encode(), 0)
            self._finalizer = weakref.finalize(self, _release, descriptor, self.path)
            return self

    @property
    def held(self) -> bool:
        return self._finalizer is not None and self._finalizer.alive

    def release(self) -> None:
        if self._finalizer is not None:
            self._finalizer()

    def __enter__(self) -> "ResultsLock":
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()
