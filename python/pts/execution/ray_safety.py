"""What the ray backend checks and sets before it hands control to ``ray.init``.

* A **local instance** is for this machine only: node IP ``127.0.0.1``, no dashboard. Ray's
  core servers (GCS, raylet, object manager, every worker) then listen on loopback only; with
  any other node IP they listen on every interface. Ray replaces a ``127.0.0.1`` node IP by the
  machine's network address on Linux (so that other nodes could join), so the local start
  keeps it as given (:func:`loopback_kept`).
* A **cluster address** is the user's explicit choice; it is checked with a plain TCP connect
  (bounded, interruptible) first, because ``ray.init`` retries an unreachable GCS for minutes
  and does not answer Ctrl-C meanwhile; then ``ray.init`` runs in a helper thread that the
  command waits for at most :data:`INIT_TIMEOUT_S` (and Ctrl-C stops the wait).
* **Ctrl-C during a local start** is held until ``ray.init`` returns, then the instance is shut
  down and KeyboardInterrupt raised: an interrupt half-way through the start would leave Ray
  processes behind. A second Ctrl-C interrupts at once.
"""

from __future__ import annotations

import signal
import socket
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

#: Seconds a TCP connect to a cluster address may take before the backend gives up.
CONNECT_TIMEOUT_S = 10.0
#: Seconds ``ray.init`` may take to join a cluster that accepted the TCP connect.
INIT_TIMEOUT_S = 30.0


class RayStartError(RuntimeError):
    """Ray could not be started or reached (the message says why and what to do)."""


#: The node IP of a local instance (Ray binds its servers to loopback for exactly this one).
LOOPBACK = "127.0.0.1"


def local_options(options: dict[str, Any]) -> dict[str, Any]:
    """``ray.init`` keywords for a local instance: ``options`` over the loopback-only defaults."""
    opts = dict(options)
    opts.setdefault("include_dashboard", False)
    opts.setdefault("dashboard_host", LOOPBACK)
    opts.setdefault("_node_ip_address", LOOPBACK)
    return opts


@contextmanager
def loopback_kept() -> Iterator[None]:
    """While the block runs, Ray keeps a loopback node IP as given.

    ``ray.init`` passes ``_node_ip_address`` through ``ray._private.services.resolve_ip_for_localhost``,
    which turns ``127.0.0.1`` into the machine's network address on Linux. A Ray without that
    function is left as it is.
    """
    try:
        from ray._private import services
    except ImportError:
        yield
        return
    original = getattr(services, "resolve_ip_for_localhost", None)
    if original is None:
        yield
        return

    def keep(host: str) -> str:
        return host if host == LOOPBACK else original(host)

    services.resolve_ip_for_localhost = keep
    try:
        yield
    finally:
        services.resolve_ip_for_localhost = original


def split_address(address: str) -> tuple[str, int] | None:
    """``(host, port)`` of ``HOST:PORT`` or ``ray://HOST:PORT``; None for ``auto`` or no port."""
    a = address.strip()
    if a.startswith("ray://"):
        a = a[len("ray://"):]
    if a == "auto" or ":" not in a:
        return None
    host, _, port = a.rpartition(":")
    host = host.strip("[]")
    try:
        p = int(port)
    except ValueError:
        raise RayStartError(f"--address {address!r}: the port must be a number") from None
    if not host or not 0 < p < 65536:
        raise RayStartError(f"--address {address!r}: expected HOST:PORT with a port in 1..65535")
    return host, p


def check_reachable(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> None:
    """A TCP connect to the address's host and port, within ``timeout_s`` (Ctrl-C interrupts it).

    Raises:
        RayStartError: nothing accepts connections there.
    """
    hp = split_address(address)
    if hp is None:
        return
    try:
        with socket.create_connection(hp, timeout=timeout_s):
            pass
    except socket.timeout:
        raise RayStartError(f"cannot reach the Ray cluster at {address}: no answer within {timeout_s:g} s "
                            "(is the head node up, and the port open to this machine?)") from None
    except OSError as e:
        reason = e.strerror or type(e).__name__
        raise RayStartError(f"cannot reach the Ray cluster at {address}: {reason} "
                            "(is Ray running there? start it with `ray start --head`)") from None


@contextmanager
def held_interrupts() -> Iterator[Callable[[], bool]]:
    """Hold SIGINT while the block runs; yields a function saying whether one arrived.

    A second SIGINT raises KeyboardInterrupt at once. Outside the main thread (where Python
    cannot install handlers) nothing is held.
    """
    if threading.current_thread() is not threading.main_thread():
        yield lambda: False
        return
    hits: list[int] = []

    def hold(signum: int, frame: object) -> None:
        hits.append(signum)
        if len(hits) > 1:
            raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, hold)
    try:
        yield lambda: bool(hits)
    finally:
        signal.signal(signal.SIGINT, previous)


def init_within(init: Callable[[], object], address: str, timeout_s: float = INIT_TIMEOUT_S) -> None:
    """Run ``init()`` (``ray.init`` joining ``address``) in a helper thread; wait ``timeout_s`` at most.

    Ray's connect loop runs in C++ and answers neither Ctrl-C nor a deadline; waiting for it
    here does both (a helper thread still stuck in it dies with the process).

    Raises:
        RayStartError: no answer within ``timeout_s``; whatever ``init`` raised, as it was.
    """
    box: dict[str, BaseException] = {}

    def run() -> None:
        try:
            init()
        except BaseException as e:  # handed to the waiting thread
            box["error"] = e

    t = threading.Thread(target=run, name="pts-ray-init", daemon=True)
    t.start()
    t.join(timeout_s)  # a join with a timeout wakes for Ctrl-C in the main thread
    if t.is_alive():
        raise RayStartError(f"the Ray cluster at {address} accepted a connection but did not answer as a "
                            f"Ray head node within {timeout_s:g} s (is it a Ray GCS port, of the same Ray version?)")
    if "error" in box:
        raise box["error"]
