"""Choosing a backend by name (what the ``--backend`` option gives)."""

from __future__ import annotations

import importlib.util
from typing import Any

from .base import RAY_MISSING, Backend
from .local import LocalBackend

#: The backend names ``get_backend`` knows, the default first.
BACKENDS = ("local", "ray")



def ray_available() -> bool:
    """Whether Ray can be imported here."""
    return importlib.util.find_spec("ray") is not None


def get_backend(name: str = "local", *, workers: int | None = None, address: str | None = None,
                **options: Any) -> Backend:
    """The backend called ``name``.

    Args:
        name: ``"local"`` (this machine; default) or ``"ray"``.
        workers: local: worker processes (default 1); ray: at most this many workers
            (default: one per CPU of the cluster).
        address: ray only: the cluster to join (``"auto"``, ``"host:6379"``, ``"ray://host:10001"``);
            None = ``$RAY_ADDRESS`` if set, else a Ray instance started on this machine.
        options: passed to the backend (``max_attempts``; ray: ``num_cpus``, ``init_options``).

    Raises:
        ValueError: unknown name, or an option the backend does not take.
        ImportError: ``"ray"`` without Ray installed (the message says how to install it).
    """
    if name == "local":
        if address is not None:
            raise ValueError("address is for the ray backend; the local backend runs on this machine")
        return LocalBackend(1 if workers is None else workers, **options)
    if name == "ray":
        if not ray_available():
            raise ImportError(RAY_MISSING)
        from .ray_backend import RayBackend

        return RayBackend(address=address, workers=workers, **options)
    raise ValueError(f"backend must be one of {', '.join(BACKENDS)}; got {name!r}")
