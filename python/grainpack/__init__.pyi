"""Type stubs of the ``grainpack`` package."""

import os
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Union

import numpy.typing as npt

from ._grainpack import DEFAULT_SCENARIO as DEFAULT_SCENARIO
from ._grainpack import GrainpackError as GrainpackError
from ._grainpack import Packing as Packing
from ._grainpack import PackingError as PackingError
from ._grainpack import PackingInterrupted as PackingInterrupted
from ._grainpack import ScenarioError as ScenarioError
from ._grainpack import __version__ as __version__
from ._scenario import Distribution as Distribution
from ._scenario import Domain as Domain
from ._scenario import Method as Method
from ._scenario import Scenario as Scenario
from . import cli as cli

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any], None]

def pack(
    scenario: ScenarioLike = None,
    /,
    *,
    overrides: Union[Mapping[str, Any], Iterable[str], None] = None,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
    progress: Union[bool, Callable[[int, int, str], Any], None] = None,
    max_particles: Optional[int] = None,
    client: Any = None,
    out: Union[str, "os.PathLike[str]", None] = None,
    **settings: Any,
) -> Packing:
    """Pack a scenario (file, dict or None for the default); keyword settings override
    keys, ``a__b=v`` setting ``a.b``; ``progress(done, total, phase)`` is called while
    packing (``True``: a tqdm bar). Returns a :class:`Packing` with ``centers``
    (n, d) float64, ``radii`` (n,) float64, ``contacts`` (m, 2) int64 and
    ``coordination`` (n,) int64 arrays."""

def measure(
    centers: npt.ArrayLike,
    radii: npt.ArrayLike,
    domain: Mapping[str, Any],
    *,
    target: Optional[Mapping[str, Any]] = None,
    contact_tolerance: Optional[float] = None,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
) -> Dict[str, Any]:
    """The ``metrics.json`` quantities of particles from elsewhere: ``centers`` (n, 2)
    or (n, 3), ``radii`` (n,), in the container ``domain``."""

def toml_value(value: Any) -> str:
    """A Python value as TOML text (strings quoted, lists as arrays, dicts inline)."""

def report(run_dir: Union[str, "os.PathLike[str]"], out: Union[str, "os.PathLike[str]", None] = None) -> List[Path]:
    """The pictures of a finished run folder (``grainpack report DIR``); their paths."""
