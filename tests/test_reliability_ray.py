"""The ray backend as an attacker and an impatient user see it (issue 23, items 1, 6, 7): a local
instance listens on loopback only, an unreachable or mute address fails within seconds and
answers Ctrl-C, and Ctrl-C during the start exits 130 without a traceback or a Ray process left."""

from __future__ import annotations

import glob
import ipaddress
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

import pts

ray = pytest.importorskip("ray", reason="the ray backend needs Ray: pip install '.[ray]' (in '.[test]')")

from pts.execution import RayBackend  # noqa: E402

pytestmark = [pytest.mark.ray, pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")]

ROOT = Path(__file__).resolve().parents[1]


def _descendants(root: int) -> set[int]:
    parent: dict[int, int] = {}
    for stat in glob.glob("/proc/[0-9]*/stat"):
        try:
            text = Path(stat).read_text()
        except OSError:
            continue
        parent[int(stat.split("/")[2])] = int(text.rsplit(")", 1)[1].split()[1])
    out, grew = {root}, True
    while grew:
        new = {p for p, pp in parent.items() if pp in out} - out
        out |= new
        grew = bool(new)
    return out


def _hex_ip(h: str) -> ipaddress.IPv4Address | ipaddress.IPv6Address:
    raw = bytes.fromhex(h)
    # /proc/net/tcp* hold the address as 32-bit words in host (little-endian) order.
    raw = b"".join(raw[i:i + 4][::-1] for i in range(0, len(raw), 4))
    return ipaddress.ip_address(raw)


def listening(pids: set[int]) -> list[tuple[str, int]]:
    """(address, port) of every TCP socket in LISTEN state held by ``pids``."""
    inodes: set[str] = set()
    for pid in pids:
        for fd in glob.glob(f"/proc/{pid}/fd/*"):
            try:
                link = os.readlink(fd)
            except OSError:
                continue
            if link.startswith("socket:["):
                inodes.add(link[8:-1])
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            f = line.split()
            if f[3] == "0A" and f[9] in inodes:  # 0A = LISTEN
                ip, port = f[1].split(":")
                found.append((str(_hex_ip(ip)), int(port, 16)))
    return found


def _loopback(addr: str) -> bool:
    ip = ipaddress.ip_address(addr)
    mapped = getattr(ip, "ipv4_mapped", None)
    return ip.is_loopback or (mapped is not None and mapped.is_loopback)


def test_a_local_ray_instance_listens_on_loopback_only() -> None:
    if ray.is_initialized():
        pytest.skip("Ray is already initialised in this process")
    b = RayBackend(num_cpus=1)
    try:
        b.start()
        ray.get(ray.remote(lambda: 1).remote())  # a worker process, with its own server
        socks = listening(_descendants(os.getpid()))
        assert ray.nodes()[0]["NodeManagerAddress"] == "127.0.0.1"
    finally:
        b.close()
    assert len(socks) >= 4, socks  # GCS, raylet (2), the driver's and the worker's core worker
    assert [s for s in socks if not _loopback(s[0])] == []


def _pts(*argv: str, env: dict[str, str] | None = None) -> subprocess.Popen[str]:
    e = dict(os.environ if env is None else env, PYTHONPATH=str(Path(pts.__file__).parents[1]))
    return subprocess.Popen([sys.executable, "-m", "pts.cli", *argv], env=e, cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.fixture(scope="module")
def trial(tmp_path_factory: pytest.TempPathFactory) -> str:
    import numpy as np

    p = tmp_path_factory.mktemp("trial") / "t.csv"
    t = np.arange(300) / 100.0
    np.savetxt(p, np.c_[t, np.sin(3 * t), (t > 1.5) * 1.0], delimiter=",", header="time,a,b", comments="")
    return str(p)


def test_an_unreachable_address_fails_within_seconds(trial: str) -> None:
    t0 = time.perf_counter()
    p = _pts("encode", trial, "--backend", "ray", "--address", "127.0.0.1:1", "-q")
    try:
        _, err = p.communicate(timeout=30)
    finally:
        p.kill()
    assert time.perf_counter() - t0 < 15
    assert p.returncode == 1 and "Traceback" not in err
    assert err.startswith("pts encode: error: cannot reach the Ray cluster at 127.0.0.1:1")


def test_an_address_that_never_answers_gives_way_to_ctrl_c(trial: str) -> None:
    with socket.socket() as mute:  # accepts connections, says nothing
        mute.bind(("0.0.0.0", 0))
        mute.listen(8)
        p = _pts("encode", trial, "--backend", "ray", "--address", f"127.0.0.1:{mute.getsockname()[1]}", "-q")
        try:
            time.sleep(4)  # past the TCP check, inside ray.init
            t0 = time.perf_counter()
            p.send_signal(signal.SIGINT)
            _, err = p.communicate(timeout=15)
        finally:
            p.kill()
    assert time.perf_counter() - t0 < 3
    assert p.returncode == 130 and "Traceback" not in err and "interrupted" in err


def _cmdlines_with(text: str) -> list[str]:
    me = {os.getpid(), os.getppid()}
    hits = []
    for c in glob.glob("/proc/[0-9]*/cmdline"):
        try:
            cmd = Path(c).read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if text in cmd and int(c.split("/")[2]) not in me:
            hits.append(cmd[:120])
    return hits


def test_ctrl_c_during_ray_start_up_exits_130_and_leaves_no_ray_process(trial: str) -> None:
    import shutil
    import tempfile

    # RAY_TMPDIR: every Ray process of this start names it on its command line (short: Ray's
    # socket paths under it must fit in 107 bytes).
    tmp = tempfile.mkdtemp(prefix="ptsray", dir="/tmp")
    p = _pts("encode", trial, "--backend", "ray", "-q", env=dict(os.environ, RAY_TMPDIR=tmp))
    try:
        t0 = time.perf_counter()
        while not glob.glob(os.path.join(tmp, "ray", "session_*")) and time.perf_counter() - t0 < 60:
            time.sleep(0.01)  # ray.init has begun
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
    finally:
        p.kill()
    assert p.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err
    deadline = time.perf_counter() + 5
    while _cmdlines_with(tmp) and time.perf_counter() < deadline:
        time.sleep(0.1)
    assert _cmdlines_with(tmp) == []
    shutil.rmtree(tmp, ignore_errors=True)
