"""Sensor specs as TOML: one ``[[sensor]]`` table per PTS symbol (a row of paper Table I).

::

    [defaults]            # optional: values every sensor gets unless it says otherwise
    threshold = 0.1

    [[sensor]]
    symbol = "0"
    channel = "l_arm_ft_force_x"   # the recording's column name (or its index)
    name = "left arm force x"
    n_r = 8                        # RSST window length (samples)
    n_c = 8                        # number of RSST windows

Keys are the fields of :class:`pts.SensorSpec`; a key left out takes the SensorSpec default.
"""

from __future__ import annotations

import json
import tomllib
from collections.abc import Sequence
from dataclasses import fields
from pathlib import Path
from typing import Any

from .spec import SensorSpec

_FIELDS = [f for f in fields(SensorSpec)]
_ALWAYS = ("symbol", "channel", "name", "n_r", "n_c")  # written even when default


class SpecFileError(ValueError):
    """A specs file that cannot be read: says which file and which sensor."""

    def __init__(self, path: str | Path, message: str):
        self.path = str(path)
        super().__init__(f"{path}: {message}")


def specs_from_toml(text: str, *, source: str = "<string>") -> list[SensorSpec]:
    """Parse specs from TOML text (see the module doc). ``source`` names it in errors."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SpecFileError(source, f"not valid TOML: {e}") from None
    unknown = set(doc) - {"sensor", "defaults"}
    if unknown:
        raise SpecFileError(source, f"unknown top-level keys {sorted(unknown)}; expected [[sensor]] tables and [defaults]")
    defaults = doc.get("defaults", {})
    sensors = doc.get("sensor", [])
    if not isinstance(defaults, dict) or not isinstance(sensors, list):
        raise SpecFileError(source, "'defaults' must be a table and 'sensor' an array of tables ([[sensor]])")
    if not sensors:
        raise SpecFileError(source, "no [[sensor]] tables")
    out = []
    for i, table in enumerate(sensors):
        if not isinstance(table, dict):
            raise SpecFileError(source, f"sensor #{i + 1} is {type(table).__name__} {table!r}, not a table; "
                                "write each sensor as a [[sensor]] table")
        row = {**defaults, **table}
        label = f"sensor #{i + 1}" + (f" ({row['symbol']!r})" if "symbol" in row else "")
        missing = [k for k in ("symbol", "n_r", "n_c") if k not in row]
        if missing:
            raise SpecFileError(source, f"{label}: missing {missing}")
        try:
            out.append(SensorSpec.from_dict(row))
        except (TypeError, ValueError) as e:
            raise SpecFileError(source, f"{label}: {e}") from None
    symbols = [s.symbol for s in out]
    if len(set(symbols)) != len(symbols):
        raise SpecFileError(source, f"symbols must be unique, got {symbols}")
    return out


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)  # a JSON string is a TOML basic string
    if isinstance(v, float):
        return repr(v)  # shortest round-trip form; 'inf' and 'nan' are TOML too
    return str(int(v))


def specs_to_toml(specs: Sequence[SensorSpec], *, header: str = "") -> str:
    """TOML text for ``specs`` that :func:`specs_from_toml` reads back to equal specs.

    Fields at their default are left out (except symbol, channel, name, n_r, n_c); ``None``
    is left out (TOML has no null, and every ``None`` field defaults to ``None``).
    """
    lines = [f"# {h}" if h else "#" for h in header.splitlines()] if header else []
    for s in specs:
        if lines:
            lines.append("")
        lines.append("[[sensor]]")
        for f in _FIELDS:
            v = getattr(s, f.name)
            if v is None or (f.name not in _ALWAYS and v == f.default):
                continue
            lines.append(f"{f.name} = {_value(v)}")
    return "\n".join(lines).lstrip("\n") + "\n"


def load_specs(path: str | Path) -> list[SensorSpec]:
    """The sensor specs in a TOML file (see the module doc).

    Raises:
        SpecFileError: (a ValueError) bad TOML, unknown keys, or a bad spec, naming the sensor.
        OSError: the file cannot be opened.
    """
    with open(path, "rb") as fh:
        raw = fh.read()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise SpecFileError(path, "not UTF-8 text") from None
    return specs_from_toml(text, source=str(path))


def save_specs(specs: Sequence[SensorSpec], path: str | Path, *, header: str = "") -> None:
    """Write ``specs`` to a TOML file; ``header`` becomes leading comment lines."""
    text = specs_to_toml(specs, header=header)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)
