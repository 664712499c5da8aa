"""Dense random disk and sphere packings for DEM.

A packing job is a *scenario* (see ``SCENARIOS.md``): the container, the particle size
distribution, the method and what to write. :func:`pack` runs one, from a TOML file or
a dict with the same structure, and returns a :class:`Packing` whose particles are
numpy arrays. The same scenario and seed give the same packing, bit for bit, here and
with the ``grainpack run`` command.

Examples
--------
>>> import grainpack
>>> box = {
...     "domain": {"type": "box", "min": [0.0, 0.0], "max": [10.0, 10.0]},
...     "radii": {"type": "uniform", "min": 0.2, "max": 0.4},
... }
>>> p = grainpack.pack(box, seed=7)
>>> p.centers.shape == (len(p), 2)
True
>>> bool(p.radii.min() >= 0.2 and p.radii.max() <= 0.4)
True
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping
from typing import Any, Union

from ._grainpack import (
    DEFAULT_SCENARIO,
    GrainpackError,
    Packing,
    PackingError,
    PackingInterrupted,
    ScenarioError,
    __version__,
)
from ._grainpack import pack as _pack
from ._grainpack import report as _report
from .scenario import Distribution, Domain, Method, Scenario

__all__ = [
    "DEFAULT_SCENARIO",
    "Distribution",
    "Domain",
    "GrainpackError",
    "Method",
    "Packing",
    "PackingError",
    "PackingInterrupted",
    "Scenario",
    "ScenarioError",
    "__version__",
    "pack",
    "report",
    "toml_value",
]

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any], None]


def pack(
    scenario: ScenarioLike = None,
    /,
    *,
    overrides: Union[Mapping[str, Any], Iterable[str], None] = None,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
    **settings: Any,
) -> Packing:
    """Pack a scenario and return the packing.

    The scenario is read, checked completely and packed with the GIL released, so
    other Python threads keep running (and several packings can run in threads).
    Ctrl-C stops the packer at a consistent state and raises
    :class:`PackingInterrupted` with the partial packing.

    Parameters
    ----------
    scenario : str, os.PathLike, dict, Scenario or None
        A TOML scenario file; or a dict with the same structure (nested dicts for the
        ``[domain]``, ``[radii]``, ... tables; values bool, int, float, str, lists,
        numpy arrays), such as a :class:`Scenario` built from :class:`Domain` and
        :class:`Distribution`; or None for the built-in default
        (:data:`DEFAULT_SCENARIO`).
    overrides : dict or list of str, optional
        Scenario keys to change, as ``{"method.variant": "AF16"}`` (values converted
        with :func:`toml_value`) or as ``["method.variant=AF16"]`` strings written like
        ``grainpack run --set``.
    base_dir : str or os.PathLike, optional
        Folder that relative file paths of a dict scenario (``domain.file``) are
        resolved against; default the current folder. A scenario file's paths are
        always resolved from the file's own folder.
    **settings
        More overrides as keywords, applied after `overrides`: a double underscore
        stands for the dot, so ``method__variant="AF16"`` sets ``method.variant``.

    Returns
    -------
    Packing
        ``centers`` (n, d) float64, ``radii`` (n,) float64, ``contacts`` (m, 2) int64,
        ``coordination`` (n,) int64, ``polygons``, ``metrics`` (dict), ``partial``,
        ``dimension``; ``write(out_dir)`` writes the scenario's output files and
        ``to_csv``, ``to_contacts``, ``to_vtk``, ``to_liggghts``, ``to_yade``,
        ``to_json``, ``to_svg``, ``to_png`` write one file each.

    Raises
    ------
    ScenarioError
        The scenario (or an override) is invalid; also a ValueError. The message names
        the file and the key; nothing was packed.
    PackingError
        The packing failed although the scenario was valid; also a RuntimeError.
    PackingInterrupted
        Interrupted with Ctrl-C; ``err.packing`` holds the partial result.

    Examples
    --------
    >>> import grainpack
    >>> box = {
    ...     "domain": {"type": "box", "min": [0.0, 0.0], "max": [10.0, 10.0]},
    ...     "radii": {"type": "uniform", "min": 0.2, "max": 0.4},
    ... }
    >>> p = grainpack.pack(box, seed=3, method__variant="AF16")
    >>> p.metrics["variant"], p.metrics["seed"], p.dimension
    ('AF16', 3, 2)
    >>> p.centers.shape == (len(p), 2) and p.contacts.shape[1] == 2
    True
    >>> q = grainpack.pack(box, overrides={"seed": 3, "method.variant": "AF16"})
    >>> bool((q.centers == p.centers).all() and (q.radii == p.radii).all())
    True

    Files for other programs, one method each:

    >>> import os, tempfile
    >>> folder = tempfile.mkdtemp()
    >>> path = p.to_liggghts(os.path.join(folder, "box.data"), density=2650.0)
    >>> open(path).readline().startswith("LIGGGHTS data file")
    True
    >>> os.path.basename(p.to_vtk(os.path.join(folder, "box.vtk")))
    'box.vtk'

    Mistakes are reported with the key at fault:

    >>> grainpack.pack(box, radii__max=-1.0)
    Traceback (most recent call last):
        ...
    grainpack.ScenarioError: <inline>: radii...
    """
    strings = _override_strings(overrides, settings)
    return _pack(scenario, strings, base_dir=base_dir)


def report(run_dir: Union[str, "os.PathLike[str]"], out: Union[str, "os.PathLike[str]", None] = None) -> list:
    """Make the pictures of a finished run, as ``grainpack report DIR`` does.

    Parameters
    ----------
    run_dir : str or os.PathLike
        The output folder of a run (``particles.csv`` and ``metrics.json``; also read
        when present: ``contacts.csv`` and the run's ``.vtk`` file, for the contact
        polygons).
    out : str or os.PathLike, optional
        Where to write the pictures; default `run_dir`.

    Returns
    -------
    list of pathlib.Path
        ``packing.png`` (2D) or ``slice.png`` (3D: sections through the middle),
        ``psd.png`` (the size distribution over the target: histogram and cumulative)
        and ``rose.png`` (contact orientations).

    Raises
    ------
    ScenarioError
        `run_dir` is not a run's output folder (a file is missing or malformed).

    Examples
    --------
    >>> import tempfile, grainpack
    >>> folder = tempfile.mkdtemp()
    >>> box = {"domain": {"type": "box", "min": [0, 0], "max": [8, 8]},
    ...        "radii": {"type": "uniform", "min": 0.2, "max": 0.4}}
    >>> _ = grainpack.pack(box).write(folder)
    >>> [p.name for p in grainpack.report(folder)]
    ['packing.png', 'psd.png', 'rose.png']
    """
    return _report(run_dir, out)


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


def _override_strings(overrides: Any, settings: Mapping[str, Any]) -> list:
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
