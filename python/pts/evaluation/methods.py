"""What a compared representation is (:class:`Method`) and the registry of methods by name.

A method turns each recording into a representation once (:meth:`Method.prepare`), compares two
representations (:meth:`Method.similarity`, higher = more similar; reference first, since some
similarities are asymmetric) and picks a class reference by its own rule
(:meth:`Method.select_reference`)::

    m = get_method("dtw")
    reps = m.prepare(recordings)
    s = m.similarity(reps[0], reps[1])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..recording import Recording


class MethodUnavailable(LookupError):
    """A method that is known by name but cannot be used in this installation."""


class Method:
    """A representation with its similarity and its reference rule.

    Subclasses set :attr:`name` and implement :meth:`prepare` and :meth:`similarity`; the
    default :meth:`select_reference` is the medoid. Methods are pickled to worker processes,
    so they hold only plain data.
    """

    name: str = "method"

    def setup(self, recordings: Sequence[Recording]) -> None:
        """Choices made once for the whole collection (e.g. window sizes from the shortest
        recording), before :meth:`prepare` runs on parts of it. Default: nothing."""

    def prepare(self, recordings: Sequence[Recording]) -> list[Any]:
        """One representation per recording, in order (each recording encoded once)."""
        raise NotImplementedError

    def similarity(self, reference: Any, current: Any) -> float:
        """How similar ``current`` is to ``reference`` (higher = more similar)."""
        raise NotImplementedError

    def select_reference(self, reps: Sequence[Any], similarities: FloatArray | None = None) -> int:
        """Index of the class reference among ``reps`` (all of one class).

        Args:
            similarities: optional ``(n, n)`` matrix, ``[i, j] = similarity(reps[i], reps[j])``
                (diagonal unused), to spare recomputing it.

        Default: the medoid, the rep with the largest summed similarity to the others
        (as reference: row sums); ties go to the lowest index.
        """
        return medoid(reps, self.similarity, similarities)

    def __repr__(self) -> str:
        return f"<method {self.name}>"


def medoid(reps: Sequence[Any], similarity: Callable[[Any, Any], float], similarities: FloatArray | None = None) -> int:
    """The index ``i`` maximising ``Σ_{j≠i} similarity(reps[i], reps[j])`` (lowest on ties)."""
    n = len(reps)
    if n == 0:
        raise ValueError("a reference needs at least one representation")
    if similarities is None:
        similarities = np.array([[similarity(a, b) if i != j else 0.0 for j, b in enumerate(reps)]
                                 for i, a in enumerate(reps)]).reshape(n, n)
    s = np.array(similarities, dtype=np.float64)
    np.fill_diagonal(s, 0.0)
    return int(np.argmax(s.sum(axis=1)))


_REGISTRY: dict[str, Callable[..., Method]] = {}


def register_method(name: str, factory: Callable[..., Method]) -> None:
    """Make ``factory(**kw)`` the method called ``name`` (replacing any before).

    The factory runs when the method is asked for (:func:`get_method`), so it may look up
    optional parts of pts then and raise :class:`MethodUnavailable` with a reason.
    """
    if not isinstance(name, str) or not name or "," in name:
        raise ValueError(f"a method name must be a non-empty str without commas, got {name!r}")
    _REGISTRY[name] = factory


def method_names() -> tuple[str, ...]:
    """The registered names, in registration order."""
    return tuple(_REGISTRY)


def get_method(name: str, **kw: Any) -> Method:
    """The method called ``name``, built with ``kw``.

    Raises:
        ValueError: no method has that name (the message lists the known ones).
        MethodUnavailable: the method exists but cannot run here (the message says why).
    """
    try:
        factory = _REGISTRY[name]
    except KeyError:
        raise ValueError(f"unknown method {name!r}; known: {', '.join(_REGISTRY)}") from None
    return factory(**kw)
