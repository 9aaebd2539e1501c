"""An experiment's output folder: one writer at a time, and the parameters its results belong to.

``OUT/params.json`` records, per job (``"learning runs"`` of the sit-up or walk experiment,
``"rar"``, ``"sweep"``), the parameters its results were made with. A rerun with the same
parameters resumes; one with other parameters is refused (:class:`ParamsMismatch`) unless
``force`` (then the stale results are cleared first), so that nothing is silently rewritten
or left stale beside new results. ``OUT/.pts.lock`` is held (``fcntl.flock``) while a job
writes, so two commands cannot write one folder at once (:class:`FolderBusy`).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TextIO

from .store import write_json

PARAMS_FILE = "params.json"
LOCK_FILE = ".pts.lock"


class ParamsMismatch(ValueError):
    """The folder holds results of other parameters (the message says which differ)."""


class FolderBusy(RuntimeError):
    """Another process is writing to the folder."""


def _plain(obj: Any) -> Any:
    return json.loads(json.dumps(obj, sort_keys=True, default=str))


def _differences(old: Any, new: Any, prefix: str = "") -> list[str]:
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for k in sorted(set(old) | set(new)):
            out += _differences(old.get(k), new.get(k), f"{prefix}{k}.")
        return out
    return [] if old == new else [f"{prefix.rstrip('.')} {old!r} -> {new!r}"]


def claim(out: Path | str, job: str, params: dict[str, Any], *, force: bool = False,
          clear: Callable[[], None] = lambda: None) -> None:
    """Record that ``out``'s ``job`` results are made with ``params``.

    Raises:
        ParamsMismatch: ``out`` holds ``job`` results of other parameters and ``force`` is False.
            With ``force``, ``clear()`` removes them and the new parameters are recorded.
    """
    out = Path(out)
    path = out / PARAMS_FILE
    new = _plain(params)
    doc: dict[str, Any] = {}
    if path.exists():
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
            if not isinstance(doc, dict):
                raise ValueError("not a JSON object")
        except (ValueError, UnicodeDecodeError) as e:
            if not force:
                raise ParamsMismatch(f"{path} is damaged ({e}): the results in {out} cannot be matched to "
                                     "parameters; choose another --out, or pass --force to replace them") from None
            doc = {}
            clear()
    old = doc.get(job)
    if old is not None and old != new:
        if not force:
            diff = "; ".join(_differences(old, new)[:6])
            raise ParamsMismatch(f"{out} holds {job} results of other parameters ({diff}); rerun with those "
                                 "to resume, choose another --out, or pass --force to replace them")
        clear()
    if old != new:
        doc[job] = new
        write_json(path, doc)


def remove(paths: list[Path]) -> None:
    """Delete the files ``paths`` (missing ones are fine)."""
    for p in paths:
        try:
            p.unlink()
        except FileNotFoundError:
            pass


@contextmanager
def locked(out: Path | str) -> Iterator[None]:
    """Hold ``out``'s lock file while the block runs.

    Raises:
        FolderBusy: another process holds it (a second command writing to the same folder).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock
        yield
        return
    fh: TextIO = open(out / LOCK_FILE, "a+", encoding="utf-8")
    try:
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.seek(0)
            holder = fh.read().strip() or "another process"
            raise FolderBusy(f"{out} is being written by {holder}; wait for it to finish, or choose another --out") from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"pid {os.getpid()}\n")
        fh.flush()
        yield
    finally:
        fh.close()  # releases the lock
