"""Python values as TOML text: scenario overrides and :meth:`Scenario.to_toml`."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any

def toml_value(value: Any) -> str:
    """Write a Python value as a TOML value, as an override needs it.

    Parameters
    ----------
    value : bool, int, float, str, os.PathLike, list, tuple, dict or numpy value
        Strings are quoted (so ``"7"`` stays a string), floats keep every digit
        (``repr``), lists become arrays and dicts inline tables.

    Returns
    -------
    str
        The TOML text.

    Examples
    --------
    >>> from grainpack import toml_value
    >>> toml_value("AF16"), toml_value(True), toml_value(7), toml_value(0.1)
    ('"AF16"', 'true', '7', '0.1')
    >>> toml_value(["csv", "vtk"])
    '["csv", "vtk"]'
    >>> toml_value({"porosity": 0.3, "sides": 5})
    '{ porosity = 0.3, sides = 5 }'
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(int(value))
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(float(value))
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, os.PathLike):
        path = os.fspath(value)
        if not isinstance(path, str):
            raise TypeError(f"a path override must be a str path, not {type(path).__name__}")
        return _toml_string(path)
    if isinstance(value, Mapping):
        items = ", ".join(f"{_toml_key(k)} = {toml_value(v)}" for k, v in value.items())
        return "{ " + items + " }" if items else "{}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if value is None:
        raise TypeError("None has no TOML equivalent; leave the key out to get its default")
    tolist = getattr(value, "tolist", None)  # numpy arrays and scalars
    if callable(tolist):
        plain = tolist()
        if type(plain) is not type(value):
            return toml_value(plain)
    raise TypeError(f"a value of type {type(value).__name__} has no TOML equivalent")


def _toml_string(s: str) -> str:
    """A TOML basic string: quotes, backslashes and control characters escaped."""
    out = ['"']
    for ch in s:
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _toml_key(key: Any) -> str:
    if not isinstance(key, str):
        raise TypeError(f"table keys must be strings, found {key!r}")
    if key and all(c.isascii() and (c.isalnum() or c in "_-") for c in key):
        return key
    return _toml_string(key)


def override_strings(overrides: Any, settings: Mapping[str, Any]) -> list:
    """``KEY=VALUE`` strings from the `overrides` argument and the keyword settings."""
    strings = []
    if overrides is None:
        pass
    elif isinstance(overrides, Mapping):
        for key, value in overrides.items():
            if not isinstance(key, str):
                raise TypeError(f"override keys must be strings, found {key!r}")
            strings.append(f"{key}={toml_value(value)}")
    elif isinstance(overrides, (str, bytes)):
        raise TypeError(
            "overrides must be a dict or a list of 'KEY=VALUE' strings, not a single string; "
            f"write overrides=[{overrides!r}]"
        )
    else:
        for item in overrides:
            if not isinstance(item, str):
                raise TypeError(f"override strings must be str, found {item!r}")
            strings.append(item)
    for name, value in settings.items():
        strings.append(f"{name.replace('__', '.')}={toml_value(value)}")
    return strings
