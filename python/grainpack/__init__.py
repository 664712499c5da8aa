"""Dense random disk and sphere packings for DEM.

A packing job is a *scenario* (its format: ``docs/scenarios.md``): the container, the
particle size distribution, the method and what to write. :func:`pack` runs one, from a
TOML file or a dict with the same structure, and returns a :class:`Packing` whose
particles are numpy arrays. The same scenario and seed give the same packing, bit for
bit, here and with the ``grainpack run`` command (``python -m grainpack``, module
:mod:`grainpack.cli`). Particles made elsewhere are measured with :func:`measure`, or
wrapped with :meth:`Packing.from_arrays` for the writers and pictures.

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

import os
from collections.abc import Iterable, Mapping
from typing import Any, Optional, Union

from . import _progress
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
from ._scenario import Distribution, Domain, Method, Scenario
from ._toml import override_strings, toml_value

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
    "measure",
    "pack",
    "report",
    "toml_value",
]

#: Public submodules, imported on first use: the ``grainpack`` command and tiled runs.
_SUBMODULES = ("cli", "tiles")

for _cls in (Distribution, Domain, Method, Scenario):
    _cls.__module__ = __name__
del _cls

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any], None]


def pack(
    scenario: ScenarioLike = None,
    /,
    *,
    overrides: Union[Mapping[str, Any], Iterable[str], None] = None,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
    progress: Union[bool, _progress.ProgressCallback, None] = None,
    max_particles: Optional[int] = None,
    client: Any = None,
    out: Union[str, "os.PathLike[str]", None] = None,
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
    progress : callable, bool or None, optional
        ``progress(done, total, phase)`` is called while packing, from the packing
        thread with the GIL held for the call only: at each change of phase and at most
        ten times a second, then once as ``(n, n, "done")`` when the packing is
        complete. `phase` is ``"generation"`` (the advancing front) or
        ``"xprotosphere"``, where `done` counts the particles placed, or
        ``"inflation"`` (XProtoSphere's last stage), where it counts thousandths of the
        final size; `total` is an estimate (``total >= done``) that may change. An
        exception raised by the callable stops the packer at a consistent state:
        :class:`PackingInterrupted` is raised with the partial packing and the
        exception as its ``__cause__``. ``True`` draws a tqdm bar (``tqdm.auto``; an
        ImportError, before anything is packed, when tqdm is not installed:
        ``pip install grainpack[progress]``). Default: no progress.
    max_particles : int, optional
        Refuse (:class:`ScenarioError`) a scenario expected to pack more particles, as
        ``grainpack run --max-particles`` does; scenarios too large for the memory are
        always refused.
    client : dask.distributed.Client, optional
        A tiled scenario (one with ``[parallel]``): pack its tiles as tasks of this
        client, into folder `out` (:func:`grainpack.tiles.pack_tiles`); a
        :class:`grainpack.tiles.TiledRun` comes back instead of a Packing.
    out : str or os.PathLike, optional
        The run folder of a tiled scenario (required with `client`; every worker must
        see it). A tiled scenario given `out` without `client` packs as its
        ``[parallel] engine`` says.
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
    if client is not None or out is not None:
        if out is None:
            raise ValueError("out: a tiled run writes its tiles to a folder; give out=...")
        from . import tiles

        return tiles.pack_tiles(
            scenario, out, client=client, overrides=overrides, base_dir=base_dir, progress=progress, **settings
        )
    strings = override_strings(overrides, settings)
    with _progress.reporter(progress) as callback:
        packing = _pack(scenario, strings, base_dir=base_dir, progress=callback, max_particles=max_particles)
        if callback is not None and not packing.partial:
            callback(len(packing), len(packing), "done")
    return packing


def measure(
    centers: Any,
    radii: Any,
    domain: Mapping[str, Any],
    *,
    target: Optional[Mapping[str, Any]] = None,
    contact_tolerance: Optional[float] = None,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
) -> dict:
    """The metrics of particles that came from elsewhere (a YADE or LIGGGHTS dump).

    The same quantities, under the same keys, as a run's ``metrics.json``: density and
    porosity in the container, contacts and coordination, fabric, overlaps, how far
    particles stick out of the container, and with a `target` the size distribution's
    fidelity. For the writers and pictures too, use :meth:`Packing.from_arrays`, of
    which this is ``.metrics``.

    Parameters
    ----------
    centers : array_like of float, shape (n, 2) or (n, 3)
        Particle centres: disks in 2D, spheres in 3D.
    radii : array_like of float, shape (n,)
        Particle radii, positive.
    domain : Domain or dict
        The container (a scenario's ``[domain]`` table), of the dimension of `centers`.
    target : Distribution or dict, optional
        The size distribution the radii should follow; without it the ``"psd"`` section is absent.
    contact_tolerance : float, optional
        Two particles touch when their gap is below this fraction of ``r_i + r_j``, in
        (0, 1]; default 0.05 (the scenario key ``method.contact_tolerance``).
    base_dir : str or os.PathLike, optional
        Folder that relative file paths of `domain` are read from.

    Returns
    -------
    dict
        ``n``, ``dimension``, ``density``, ``porosity``, ``coordination``,
        ``contacts``, ``fabric_eigenvalues``, ``overlap``, ``containment_worst_rel``,
        ``psd``, ``radius``, ``domain``, ... with ``algorithm`` ``"imported"``.

    Raises
    ------
    ValueError
        An array of the wrong shape or with a bad value, named in the message.
    ScenarioError
        `domain` or `target` is not a valid scenario table.

    Examples
    --------
    Eight unit spheres on a cubic lattice of spacing 2, in the 4 x 4 x 4 box they fill:

    >>> import itertools, math
    >>> import numpy as np, grainpack
    >>> centers = np.array(list(itertools.product([1.0, 3.0], repeat=3)))
    >>> m = grainpack.measure(centers, np.ones(8), grainpack.Domain.box([0, 0, 0], [4, 4, 4]))
    >>> m["n"], m["contacts"], m["coordination"], m["overlap"]["count"]
    (8, 12, 3.0, 0)
    >>> math.isclose(m["density"], math.pi / 6)
    True
    >>> grainpack.measure(centers, np.ones(7), {"type": "box", "min": [0, 0, 0], "max": [4, 4, 4]})
    Traceback (most recent call last):
        ...
    ValueError: radii: expected shape (n,) = (8,) as centers has, got (7,)
    """
    options: dict = {"target": target, "base_dir": base_dir}
    if contact_tolerance is not None:
        options["contact_tolerance"] = contact_tolerance
    return Packing.from_arrays(centers, radii, domain, **options).metrics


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


def __getattr__(name: str) -> Any:
    """The public submodules (:mod:`grainpack.cli`), imported on first use."""
    if name in _SUBMODULES:
        import importlib

        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list:
    """The public API only."""
    return sorted([*__all__, *_SUBMODULES])
