"""Type stubs of the ``grainpack`` package."""

import os
from pathlib import Path
from typing import Any, Iterable, List, Mapping, Union

from ._grainpack import DEFAULT_SCENARIO as DEFAULT_SCENARIO
from ._grainpack import GrainpackError as GrainpackError
from ._grainpack import Packing as Packing
from ._grainpack import PackingError as PackingError
from ._grainpack import PackingInterrupted as PackingInterrupted
from ._grainpack import ScenarioError as ScenarioError
from ._grainpack import __version__ as __version__
from .scenario import Distribution as Distribution
from .scenario import Domain as Domain
from .scenario import Method as Method
from .scenario import Scenario as Scenario

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any], None]

def pack(
    scenario: ScenarioLike = None,
    /,
    *,
    overrides: Union[Mapping[str, Any], Iterable[str], None] = None,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
    **settings: Any,
) -> Packing:
    """Pack a scenario (file, dict or None for the default); keyword settings override
    keys, ``a__b=v`` setting ``a.b``. Returns a :class:`Packing` with ``centers``
    (n, d) float64, ``radii`` (n,) float64, ``contacts`` (m, 2) int64 and
    ``coordination`` (n,) int64 arrays."""

def toml_value(value: Any) -> str:
    """A Python value as TOML text (strings quoted, lists as arrays, dicts inline)."""

def report(run_dir: Union[str, "os.PathLike[str]"], out: Union[str, "os.PathLike[str]", None] = None) -> List[Path]:
    """The pictures of a finished run folder (``grainpack report DIR``); their paths."""
