"""Type stubs of ``grainpack.scenario``: scenario builders."""

import os
from collections.abc import Iterator, Mapping, Sequence
from typing import Any, Optional, Union

PathLike = Union[str, "os.PathLike[str]"]

class _Table(Mapping[str, Any]):
    def __getitem__(self, key: str) -> Any: ...
    def __iter__(self) -> Iterator[str]: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> dict: ...

class Domain(_Table):
    @property
    def dimension(self) -> int: ...
    @classmethod
    def box(cls, min: Sequence[float], max: Sequence[float], *, seed_position: Optional[Sequence[float]] = ...) -> Domain: ...
    @classmethod
    def circle(cls, center: Sequence[float], radius: float, *, seed_position: Optional[Sequence[float]] = ...) -> Domain: ...
    @classmethod
    def sphere(cls, center: Sequence[float], radius: float, *, seed_position: Optional[Sequence[float]] = ...) -> Domain: ...
    @classmethod
    def cylinder(
        cls, center: Sequence[float], radius: float, height: float, *, seed_position: Optional[Sequence[float]] = ...
    ) -> Domain: ...
    @classmethod
    def polygon(
        cls,
        rings: Optional[Sequence[Sequence[Sequence[float]]]] = ...,
        *,
        file: Optional[PathLike] = ...,
        scale: Optional[float] = ...,
        seed_position: Optional[Sequence[float]] = ...,
    ) -> Domain: ...
    @classmethod
    def image(
        cls,
        file: PathLike,
        *,
        solid: Optional[str] = ...,
        threshold: Optional[float] = ...,
        pixel_size: Optional[float] = ...,
        width: Optional[int] = ...,
        height: Optional[int] = ...,
        dtype: Optional[str] = ...,
        seed_position: Optional[Sequence[float]] = ...,
    ) -> Domain: ...
    @classmethod
    def mesh(
        cls, file: PathLike, *, fit: Optional[float] = ..., scale: Optional[float] = ..., seed_position: Optional[Sequence[float]] = ...
    ) -> Domain: ...

class Distribution(_Table):
    @classmethod
    def constant(cls, value: float) -> Distribution: ...
    @classmethod
    def uniform(cls, min: float, max: float, *, basis: Optional[str] = ...) -> Distribution: ...
    @classmethod
    def lognormal(cls, mu: float, sigma: float, min: float, max: float, *, basis: Optional[str] = ...) -> Distribution: ...
    @classmethod
    def normal(cls, mean: float, std: float, min: float, max: float, *, basis: Optional[str] = ...) -> Distribution: ...
    @classmethod
    def discrete(cls, values: Sequence[float], weights: Sequence[float], *, basis: Optional[str] = ...) -> Distribution: ...
    @classmethod
    def histogram(cls, edges: Sequence[float], weights: Sequence[float], *, basis: Optional[str] = ...) -> Distribution: ...
    @classmethod
    def sieve(cls, diameters: Sequence[float], passing: Sequence[float]) -> Distribution: ...

class Method(_Table):
    @classmethod
    def advancing_front(cls, variant: Optional[str] = ..., **params: Any) -> Method: ...
    @classmethod
    def xprotosphere(cls, **params: Any) -> Method: ...

class Scenario(_Table):
    def __init__(
        self,
        domain: Mapping[str, Any],
        radii: Mapping[str, Any],
        method: Optional[Mapping[str, Any]] = ...,
        *,
        name: Optional[str] = ...,
        seed: Optional[int] = ...,
        dimension: Optional[int] = ...,
        formats: Optional[Sequence[str]] = ...,
    ) -> None: ...
    def to_toml(self) -> str: ...
    def write(self, path: PathLike) -> str: ...
