"""Atomic file writes: a temporary file of a unique name in the same folder, renamed over the
target when it is complete, so an interrupted write (Ctrl-C, kill -9, a full disk) leaves the
previous file whole and two writers never share a temporary file."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO


def _umask() -> int:
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)  # elsewhere: read it by setting it (and put it back at once)
    os.umask(mask)
    return mask


def _mode(path: Path) -> int:
    """The new file's permissions: the replaced file's, else what ``open`` would give (0666 less the umask)."""
    try:
        return os.stat(path).st_mode & 0o7777
    except OSError:
        return 0o666 & ~_umask()


@contextmanager
def atomic(path: Path | str) -> Iterator[IO[bytes]]:
    """A binary file that replaces ``path`` when the block ends (and vanishes if it raises)."""
    path = Path(path)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as e:  # name the file asked for, not the temporary one beside it
        raise type(e)(e.errno, e.strerror, str(path)) from None
    try:
        if hasattr(os, "fchmod"):
            os.fchmod(fd, _mode(path))  # mkstemp makes it 0600
        with os.fdopen(fd, "wb") as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
