"""YARP ``yarpdatadumper`` dumps: one folder (``data.log`` + ``info.log``) per port.

::

    rec = pts.io.load("dumps/icub/left_leg/state_o")        # one port: channels "<port>/<i>"
    rec = pts.io.yarp.load_ports(["dumps/a", "dumps/b"], rate_hz=100)   # ports on one clock
    rec = pts.io.yarp.load_icub("dumps/", task="situp")     # named by the iCub port map
    pts.io.yarp.save(rec, "out/left_leg", port="/icub/left_leg/state:o")
    pts.io.yarp.save_icub(sim_recording, "out/")            # as a real iCub's dump

See :mod:`pts.io.yarp.dumper` for the layout and :mod:`pts.io.yarp.icub` for the port map.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ...recording import Recording, combine
from .dumper import find_dumps, is_dump, read, read_info, write
from .icub import PORTS, load_icub, port_of, save_icub


def save(rec: Any, folder: str | Path, *, port: str = "/pts", stamp: str = "rx") -> Path:
    """Write one recording as the dump of ``port`` (see :func:`pts.io.yarp.dumper.write`)."""
    return write(Recording.from_any(rec), folder, port=port, stamp=stamp)


def load_ports(folders: Sequence[str | Path], *, rate_hz: float, clock: str = "tx", **options: Any) -> Recording:
    """Several ports' dumps (each on its own clock) as one Recording at ``rate_hz`` over the span
    they all cover (:func:`pts.combine`); channels ``"<port>/<i>"``; ``options`` go to :func:`read`."""
    return combine([read(f, clock=clock, **options) for f in folders], rate_hz)


__all__ = ["PORTS", "find_dumps", "is_dump", "load_icub", "load_ports", "port_of", "read", "read_info",
           "save", "save_icub", "write"]
