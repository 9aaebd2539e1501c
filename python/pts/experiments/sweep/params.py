"""The parameters a sweep can vary, and ``NAME=VALUES`` specs (``epsilon=0.3,0.5``, ``seed=0..99``).

Every point of a sweep is one assignment of the swept parameters; a *unit* is a point and a
seed: one learning run. Parameters not swept keep the experiment's defaults (paper Sec. III).
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..paper import ALL_REWARDS as REWARDS

#: Aliases people write for the paper's symbols.
ALIASES = {"gamma": "discount", "lambda": "discount", "lam": "discount", "eps": "epsilon", "c^E": "c_e",
           "c^T": "c_t", "rewards": "reward", "seeds": "seed"}


@dataclass(frozen=True)
class ParamKind:
    """A sweepable parameter: its value type and what it means."""

    kind: str  # "float", "int" or "reward"
    help: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False


PARAMS: dict[str, ParamKind] = {
    "alpha": ParamKind("float", "learning rate α of eq. (4), in [0, 1]", 0.0, 1.0),
    "discount": ParamKind("float", "discount λ of eq. (4) (alias gamma, lambda), in [0, 1]", 0.0, 1.0),
    "epsilon": ParamKind("float", "exploration ε, in [0, 1]", 0.0, 1.0),
    "q_init": ParamKind("float", "initial Q value"),
    "max_episodes": ParamKind("int", "episodes after which a run has failed, >= n_consecutive", 1),
    "n_consecutive": ParamKind("int", "successes in a row that converge, >= 1", 1),
    "c_e": ParamKind("float", "scale c^E of eq. (9) (default: calibrated on the demonstrations), > 0", 0.0,
                     low_open=True),
    "c_t": ParamKind("float", "scale c^T of eq. (10) (default: calibrated), > 0", 0.0, low_open=True),
    "reward": ParamKind("reward", "sub-goal reward: none, PTS, ED, TW"),
    "seed": ParamKind("int", "the run's seed (learn(seed=...)), >= 0", 0),
}
#: Per-sensor RSST windows: ``n_r.SYMBOL`` / ``n_c.SYMBOL`` (the demonstrations are re-encoded).
RSST_FIELDS = ("n_r", "n_c")

_RANGE = re.compile(r"^(-?\d+)\.\.(-?\d+)(?::(\d+))?$")


class ParamError(ValueError):
    """A parameter spec that cannot be used (the message says what is allowed)."""


def canonical(name: str) -> str:
    """The parameter's own name (aliases resolved); ``n_r.SYMBOL`` kept as it is.

    Raises:
        ParamError: an unknown name.
    """
    name = ALIASES.get(name.strip(), name.strip())
    if name in PARAMS:
        return name
    field, dot, symbol = name.partition(".")
    if dot and field in RSST_FIELDS and symbol:
        return name
    known = ", ".join(list(PARAMS) + [f"{f}.SYMBOL" for f in RSST_FIELDS])
    raise ParamError(f"unknown parameter {name!r}; known: {known}")


def kind_of(name: str) -> ParamKind:
    """The :class:`ParamKind` of a canonical name."""
    if name in PARAMS:
        return PARAMS[name]
    return ParamKind("int", "RSST window of one sensor, >= 1", 1)


def parse_values(name: str, text: str) -> tuple[Any, ...]:
    """The values of ``text`` for parameter ``name``: a comma list; integers also as ``A..B``
    (inclusive) or ``A..B:STEP``.

    Raises:
        ParamError: empty, malformed, repeated or out-of-range values.
    """
    k = kind_of(name)
    values: list[Any] = []
    for part in (p.strip() for p in text.split(",")):
        if not part:
            raise ParamError(f"{name}: empty value in {text!r} (write e.g. {name}=1,2,3)")
        if ".." in part:
            if k.kind != "int":
                raise ParamError(f"{name}: ranges A..B are for integer parameters; list the values: {name}=0.1,0.2")
            m = _RANGE.match(part)
            if not m:
                raise ParamError(f"{name}: {part!r} is not a range; write A..B or A..B:STEP with integers")
            a, b, step = int(m[1]), int(m[2]), int(m[3] or 1)
            if b < a or step < 1:
                raise ParamError(f"{name}: range {part!r} is empty (A..B needs A <= B, STEP >= 1)")
            values.extend(range(a, b + 1, step))
        else:
            values.append(_one(name, k, part))
    for v in values:
        _check_range(name, k, v)
    dup = sorted({str(v) for v in values if values.count(v) > 1})
    if dup:
        raise ParamError(f"{name}: values repeated: {', '.join(dup)}")
    return tuple(values)


def _one(name: str, k: ParamKind, s: str) -> Any:
    if k.kind == "reward":
        match = [r for r in REWARDS if r.lower() == s.lower()]
        if not match:
            raise ParamError(f"reward: {s!r} is not one of {', '.join(REWARDS)}")
        return match[0]
    try:
        if k.kind == "int":
            return int(s)
        v = float(s)
    except ValueError:
        raise ParamError(f"{name}: {s!r} is not {'an integer' if k.kind == 'int' else 'a number'}") from None
    if v != v or v in (float("inf"), float("-inf")):
        raise ParamError(f"{name}: {s!r} is not a finite number")
    return v


def _check_range(name: str, k: ParamKind, v: Any) -> None:
    if k.kind == "reward":
        return
    if k.low is not None and (v <= k.low if k.low_open else v < k.low):
        raise ParamError(f"{name}: {v} is out of range ({k.help})")
    if k.high is not None and v > k.high:
        raise ParamError(f"{name}: {v} is out of range ({k.help})")


def parse_spec(spec: str) -> tuple[str, tuple[Any, ...]]:
    """``"NAME=VALUES"`` → (canonical name, values).

    Raises:
        ParamError: no ``=``, an unknown name, or bad values.
    """
    name, eq, text = spec.partition("=")
    if not eq or not name.strip():
        raise ParamError(f"{spec!r}: write NAME=VALUES, e.g. epsilon=0.3,0.5 or seed=0..99")
    n = canonical(name)
    return n, parse_values(n, text)


@dataclass(frozen=True)
class Grid:
    """The swept parameters in the order given (seed and reward always present).

    Attributes:
        axes: (name, values) of each swept parameter other than seed and reward.
        rewards: the rewards swept (default PTS).
        seeds: the run seeds (default 0..9).
    """

    axes: tuple[tuple[str, tuple[Any, ...]], ...]
    rewards: tuple[str, ...] = ("PTS",)
    seeds: tuple[int, ...] = tuple(range(10))

    @property
    def names(self) -> tuple[str, ...]:
        """The swept parameter names other than seed and reward."""
        return tuple(n for n, _ in self.axes)

    def points(self) -> list[tuple[tuple[str, Any], ...]]:
        """Every assignment of the swept parameters and the reward, in grid order."""
        names = self.names + ("reward",)
        lists = [v for _, v in self.axes] + [self.rewards]
        return [tuple(zip(names, combo)) for combo in itertools.product(*lists)]

    def __len__(self) -> int:
        return len(self.points()) * len(self.seeds)


def make_grid(specs: Sequence[str | tuple[str, Sequence[Any]]], *, rewards: Sequence[str] | None = None) -> Grid:
    """The grid of ``specs`` (``"NAME=VALUES"`` strings or (name, values) pairs).

    Raises:
        ParamError: a bad spec, a parameter given twice, reward given both in ``specs`` and
            ``rewards``, or a point with max_episodes < n_consecutive.
    """
    axes: dict[str, tuple[Any, ...]] = {}
    for s in specs:
        if isinstance(s, str):
            name, values = parse_spec(s)
        else:
            name = canonical(s[0])
            values = parse_values(name, ",".join(str(v) for v in s[1]))
        if name in axes:
            raise ParamError(f"{name} is given twice; list all its values in one --param {name}=...")
        axes[name] = values
    if rewards is not None:
        if "reward" in axes:
            raise ParamError("give the rewards once: --reward or --param reward=..., not both")
        axes["reward"] = parse_values("reward", ",".join(rewards))
    grid = Grid(
        axes=tuple((n, v) for n, v in axes.items() if n not in ("seed", "reward")),
        rewards=axes.get("reward", ("PTS",)),
        seeds=axes.get("seed", tuple(range(10))),
    )
    for point in grid.points():
        d = dict(point)
        m, n = d.get("max_episodes", 40), d.get("n_consecutive", 3)
        if m < n:
            raise ParamError(f"max_episodes={m} < n_consecutive={n}: a run could never converge")
    return grid


def label(point: Sequence[tuple[str, Any]], seed: int | None = None) -> str:
    """``epsilon=0.3 reward=PTS seed=4`` (progress lines, messages)."""
    parts = [f"{n}={v:g}" if isinstance(v, float) else f"{n}={v}" for n, v in point]
    return " ".join(parts + ([] if seed is None else [f"seed={seed}"]))
