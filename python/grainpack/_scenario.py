"""Scenarios built in code: :class:`Domain`, :class:`Distribution`, :class:`Method` and
:class:`Scenario`.

Each object is a read-only mapping with exactly the keys of the matching scenario table
(``docs/scenarios.md``), so it goes wherever a dict does: :func:`grainpack.pack` takes a
:class:`Scenario` (or a dict holding these objects) as it takes a TOML file.
The values are checked by the same reader as a file's, when packing: a mistake raises
:class:`grainpack.ScenarioError` naming the key.

Examples
--------
>>> import grainpack
>>> from grainpack import Distribution, Domain, Scenario
>>> sc = Scenario(
...     Domain.box([0, 0], [10, 10]),
...     Distribution.uniform(0.2, 0.4),
...     seed=7,
... )
>>> sc["domain"]["type"], sc["radii"]["max"], sc["dimension"]
('box', 0.4, 2)
>>> p = grainpack.pack(sc)
>>> p.metrics["seed"], p.dimension
(7, 2)
>>> print(sc.to_toml())
dimension = 2
seed = 7
<BLANKLINE>
[domain]
type = "box"
min = [0, 0]
max = [10, 10]
<BLANKLINE>
[radii]
type = "uniform"
min = 0.2
max = 0.4
<BLANKLINE>
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping, Sequence
from typing import Any, Optional, Union

from ._toml import toml_value

__all__ = ["Distribution", "Domain", "Method", "Scenario"]

PathLike = Union[str, "os.PathLike[str]"]


def _plain(value: Any) -> Any:
    """Plain Python values: numpy arrays and scalars through ``tolist()``, paths as str,
    mappings as dicts, tuples as lists."""
    if isinstance(value, _Table):
        return value.to_dict()
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    tolist = getattr(value, "tolist", None)
    if callable(tolist) and not isinstance(value, (str, bytes)):
        return _plain(tolist())
    return value


class _Table(Mapping):
    """A read-only mapping of one scenario table; ``None`` values are left out."""

    _kind = "table"

    def __init__(self, **items: Any) -> None:
        self._items = {k: _plain(v) for k, v in items.items() if v is not None}

    def __getitem__(self, key: str) -> Any:
        return self._items[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def to_dict(self) -> dict:
        """A plain (deep-copied) dict of the table."""
        return _plain(self._items)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self._items.items())
        return f"{type(self).__name__}({args})"

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Mapping):
            return self.to_dict() == _plain(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]


class Domain(_Table):
    """The container (the ``[domain]`` table). Build one with a class method.

    Every constructor takes an optional `seed_position`, where the advancing front starts.

    Examples
    --------
    >>> from grainpack import Domain
    >>> Domain.circle([0, 0], 10.0)
    Domain(type='circle', center=[0, 0], radius=10.0)
    >>> Domain.box([0, 0, 0], [1, 1, 2]).dimension
    3
    >>> Domain.polygon([[(0, 0), (4, 0), (4, 3)]]).to_dict()
    {'type': 'polygon', 'rings': [[[0, 0], [4, 0], [4, 3]]]}
    """

    @property
    def dimension(self) -> int:
        """2 or 3, from the domain type (a box: from its corners)."""
        kind = self._items.get("type")
        if kind == "box":
            return len(self._items.get("min", [0, 0]))
        return 3 if kind in ("sphere", "cylinder", "mesh", "volume") else 2

    @classmethod
    def box(cls, min: Sequence[float], max: Sequence[float], *, seed_position: Optional[Sequence[float]] = None) -> "Domain":
        """An axis-aligned box between corners `min` and `max` (2 or 3 numbers each)."""
        return cls(type="box", min=min, max=max, seed_position=seed_position)

    @classmethod
    def circle(cls, center: Sequence[float], radius: float, *, seed_position: Optional[Sequence[float]] = None) -> "Domain":
        """A circle (2D)."""
        return cls(type="circle", center=center, radius=radius, seed_position=seed_position)

    @classmethod
    def sphere(cls, center: Sequence[float], radius: float, *, seed_position: Optional[Sequence[float]] = None) -> "Domain":
        """A ball (3D)."""
        return cls(type="sphere", center=center, radius=radius, seed_position=seed_position)

    @classmethod
    def cylinder(
        cls, center: Sequence[float], radius: float, height: float, *, seed_position: Optional[Sequence[float]] = None
    ) -> "Domain":
        """A cylinder with its axis along z; `center` is the centre of its base (3D)."""
        return cls(type="cylinder", center=center, radius=radius, height=height, seed_position=seed_position)

    @classmethod
    def polygon(
        cls,
        rings: Optional[Sequence[Sequence[Sequence[float]]]] = None,
        *,
        file: Optional[PathLike] = None,
        scale: Optional[float] = None,
        seed_position: Optional[Sequence[float]] = None,
    ) -> "Domain":
        """A polygon with holes (2D): `rings` (first the outer boundary, then holes, each a
        list of ``(x, y)``) or a `file` (``.geojson``, ``.wkt``, ``.svg``)."""
        return cls(type="polygon", rings=rings, file=file, scale=scale, seed_position=seed_position)

    @classmethod
    def image(
        cls,
        file: PathLike,
        *,
        solid: Optional[str] = None,
        threshold: Optional[float] = None,
        pixel_size: Optional[float] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        dtype: Optional[str] = None,
        seed_position: Optional[Sequence[float]] = None,
    ) -> "Domain":
        """The solid phase of an image (2D): ``solid="black"`` / ``"white"`` or a
        `threshold`; `width`, `height`, `dtype` for headerless ``.raw`` files."""
        return cls(
            type="image", file=file, solid=solid, threshold=threshold, pixel_size=pixel_size,
            width=width, height=height, dtype=dtype, seed_position=seed_position,
        )

    @classmethod
    def mesh(
        cls,
        file: PathLike,
        *,
        fit: Optional[float] = None,
        scale: Optional[float] = None,
        seed_position: Optional[Sequence[float]] = None,
    ) -> "Domain":
        """The inside of a closed triangle mesh (3D; ``.obj``, ``.stl``, ``.ply``), scaled
        so the longest side of its bounding box is `fit`, or by `scale`."""
        return cls(type="mesh", file=file, fit=fit, scale=scale, seed_position=seed_position)

    @classmethod
    def volume(
        cls,
        file: PathLike,
        *,
        solid: Optional[float] = None,
        threshold: Optional[float] = None,
        voxel_size: Optional[float] = None,
        crop: Optional[Sequence[Sequence[int]]] = None,
        shape: Optional[Sequence[int]] = None,
        dtype: Optional[str] = None,
        seed_position: Optional[Sequence[float]] = None,
    ) -> "Domain":
        """The solid phase of a 3D image (a multi-page ``.tif``, a ``.zip`` holding one, or a
        ``.raw`` with `shape` and `dtype`): voxels of value `solid`, or at least `threshold`;
        optional `crop` ``[[x0, x1], [y0, y1], [z0, z1]]`` in voxels."""
        return cls(
            type="volume", file=file, solid=solid, threshold=threshold, voxel_size=voxel_size, crop=crop,
            shape=shape, dtype=dtype, seed_position=seed_position,
        )


class Distribution(_Table):
    """The particle size distribution (the ``[radii]`` table), by number of particles
    unless ``basis="volume"`` (weights are mass fractions).

    Examples
    --------
    >>> from grainpack import Distribution
    >>> Distribution.lognormal(-2.0, 0.5, 0.03, 0.5)
    Distribution(type='lognormal', mu=-2.0, sigma=0.5, min=0.03, max=0.5)
    >>> Distribution.discrete([1.0, 1.4], [1, 1], basis="volume")["basis"]
    'volume'
    """

    @classmethod
    def constant(cls, value: float) -> "Distribution":
        """Every radius is `value`."""
        return cls(type="constant", value=value)

    @classmethod
    def uniform(cls, min: float, max: float, *, basis: Optional[str] = None) -> "Distribution":
        """Radii uniform in ``[min, max]``."""
        return cls(type="uniform", min=min, max=max, basis=basis)

    @classmethod
    def lognormal(cls, mu: float, sigma: float, min: float, max: float, *, basis: Optional[str] = None) -> "Distribution":
        """``ln r`` normal with mean `mu` and deviation `sigma`, truncated to ``[min, max]``."""
        return cls(type="lognormal", mu=mu, sigma=sigma, min=min, max=max, basis=basis)

    @classmethod
    def normal(cls, mean: float, std: float, min: float, max: float, *, basis: Optional[str] = None) -> "Distribution":
        """Normal radii, truncated to ``[min, max]``."""
        return cls(type="normal", mean=mean, std=std, min=min, max=max, basis=basis)

    @classmethod
    def discrete(cls, values: Sequence[float], weights: Sequence[float], *, basis: Optional[str] = None) -> "Distribution":
        """A few sizes with their weights (bidisperse: two values)."""
        return cls(type="discrete", values=values, weights=weights, basis=basis)

    @classmethod
    def histogram(cls, edges: Sequence[float], weights: Sequence[float], *, basis: Optional[str] = None) -> "Distribution":
        """A piecewise-constant density: `weights` of the bins between `edges`."""
        return cls(type="histogram", edges=edges, weights=weights, basis=basis)

    @classmethod
    def sieve(cls, diameters: Sequence[float], passing: Sequence[float]) -> "Distribution":
        """A grading curve: percent by mass `passing` each sieve of the `diameters`."""
        return cls(type="sieve", diameters=diameters, passing=passing)


class Method(_Table):
    """The packer and its parameters (the ``[method]`` table).

    Examples
    --------
    >>> from grainpack import Method
    >>> Method.advancing_front("AFMeshOLSIS", ols_trigger={"porosity": 0.222, "sides": 5})["variant"]
    'AFMeshOLSIS'
    """

    @classmethod
    def advancing_front(cls, variant: Optional[str] = None, **params: Any) -> "Method":
        """The 2D advancing front: `variant` (``AF16``, ``AFMesh``, ... ``AFMeshOLSISBS``)
        and any of its keys (``max_rejections``, ``ols_trigger``, ``densify``, ...)."""
        return cls(algorithm="advancing-front", variant=variant, **params)

    @classmethod
    def xprotosphere(cls, **params: Any) -> "Method":
        """XProtoSphere (3D) with any of its keys (``insertions``, ``relax``, ...)."""
        return cls(algorithm="xprotosphere", **params)


class Scenario(_Table):
    """A whole scenario: give it to :func:`grainpack.pack`, or write it as TOML.

    Parameters
    ----------
    domain : Domain or dict
        The container.
    radii : Distribution or dict
        The size distribution.
    method : Method or dict, optional
        Default: the advancing front's default variant (2D).
    name : str, optional
        Used for output file names.
    seed : int, optional
        Default 1.
    dimension : int, optional
        Default: the domain's (:attr:`Domain.dimension`).
    formats : list of str, optional
        ``[output] formats``: ``csv``, ``json``, ``vtk``, ``liggghts``, ``yade``,
        ``png``, ``svg``, ``contacts``.
    """

    def __init__(
        self,
        domain: Mapping[str, Any],
        radii: Mapping[str, Any],
        method: Optional[Mapping[str, Any]] = None,
        *,
        name: Optional[str] = None,
        seed: Optional[int] = None,
        dimension: Optional[int] = None,
        formats: Optional[Sequence[str]] = None,
    ) -> None:
        if dimension is None:
            dimension = domain.dimension if isinstance(domain, Domain) else None
        output = {"formats": list(formats)} if formats is not None else None
        super().__init__(name=name, dimension=dimension, seed=seed, domain=domain, radii=radii, method=method, output=output)

    def to_toml(self) -> str:
        """The scenario as TOML text (the format of scenario files)."""
        lines = []
        tables = []
        for key, value in self._items.items():
            if isinstance(value, Mapping):
                tables.append((key, value))
            else:
                lines.append(f"{key} = {toml_value(value)}")
        for key, table in tables:
            lines.append("")
            lines.append(f"[{key}]")
            for k, v in table.items():
                lines.append(f"{k} = {toml_value(v)}")
        return "\n".join(lines) + "\n"

    def write(self, path: PathLike) -> str:
        """Write the scenario as a TOML file; returns the path. Relative file paths in it
        will be read from the file's folder."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.to_toml())
        return os.fspath(path)
