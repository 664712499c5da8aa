"""Type stubs of the compiled module ``grainpack._grainpack``."""

import os
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_SCENARIO: str
"""The built-in default scenario (TOML text): the Bagi (2005) 100 x 100 box, uniform
radii 0.06-0.42, AFMesh."""

class GrainpackError(Exception):
    """Base class of every error grainpack raises."""

class ScenarioError(GrainpackError, ValueError):
    """The scenario is invalid; nothing was packed. One line per problem in ``str(err)``."""

    problems: List[Tuple[str, str, str]]
    """``(file, key, message)`` for each problem; ``key`` is the dotted scenario key."""

class PackingError(GrainpackError, RuntimeError):
    """Packing or writing failed although the scenario was valid."""

class PackingInterrupted(GrainpackError):
    """The packing was interrupted (Ctrl-C)."""

    packing: Optional["Packing"]
    """The partial packing (``partial`` is True), or None."""

class Packing:
    """The result of one packing run. Arrays are read-only and shared; copy to modify."""

    @property
    def centers(self) -> npt.NDArray[np.float64]:
        """Particle centres, shape ``(n, dimension)``: ``(n, 2)`` for disks."""
    @property
    def radii(self) -> npt.NDArray[np.float64]:
        """Particle radii, shape ``(n,)``."""
    @property
    def contacts(self) -> npt.NDArray[np.int64]:
        """Contact pairs ``i < j``, sorted, shape ``(m, 2)``."""
    @property
    def coordination(self) -> npt.NDArray[np.int64]:
        """Contacts per particle, shape ``(n,)``."""
    @property
    def polygons(self) -> Optional[List[List[int]]]:
        """2D: the void polygons of the contact mesh as particle-index loops; None in 3D."""
    @property
    def metrics(self) -> Dict[str, Any]:
        """Everything ``metrics.json`` holds (a new dict on each access)."""
    @property
    def scenario(self) -> Dict[str, Any]:
        """The scenario that was run, after overrides (a new dict on each access)."""
    @property
    def name(self) -> str:
        """The scenario's name, used for output file names."""
    @property
    def partial(self) -> bool:
        """True when the run was interrupted before the packer finished."""
    @property
    def dimension(self) -> int:
        """2 (disks) or 3 (spheres)."""
    @property
    def bounds(self) -> npt.NDArray[np.float64]:
        """Bounding box of the container, shape ``(2, dimension)``: ``[min, max]``."""
    def write(self, out_dir: Union[str, "os.PathLike[str]"]) -> List[Path]:
        """Write ``particles.csv``, ``metrics.json`` and the scenario's formats into
        ``out_dir``, exactly as ``grainpack run``; returns the paths written."""
    def to_csv(self, path: Union[str, "os.PathLike[str]"]) -> Path:
        """Particles as CSV (``x,y,r`` or ``x,y,z,r``); returns the path."""
    def to_contacts(self, path: Union[str, "os.PathLike[str]"]) -> Path:
        """Contacts as CSV with branch vectors, distance and gap."""
    def to_vtk(self, path: Union[str, "os.PathLike[str]"]) -> Path:
        """Legacy VTK polydata for ParaView (radius, id, coordination point data)."""
    def to_liggghts(self, path: Union[str, "os.PathLike[str]"], density: float = 2500.0) -> Path:
        """LIGGGHTS / LAMMPS ``read_data`` file, ``atom_style sphere``."""
    def to_yade(self, path: Union[str, "os.PathLike[str]"]) -> Path:
        """YADE text, ``x y z r`` a line, for ``ymport.text``."""
    def to_json(self, path: Union[str, "os.PathLike[str]"]) -> Path:
        """The metrics and the scenario as JSON (``metrics.json``)."""
    def to_svg(self, path: Union[str, "os.PathLike[str]"]) -> Path:
        """SVG picture of a 2D packing."""
    def to_png(self, path: Union[str, "os.PathLike[str]"], *, polygons: bool = True, size: int = 1600) -> Path:
        """PNG picture: the 2D packing, or sections through a 3D one."""
    def __len__(self) -> int: ...
    @classmethod
    def from_arrays(
        cls,
        centers: npt.ArrayLike,
        radii: npt.ArrayLike,
        domain: Mapping[str, Any],
        *,
        target: Optional[Mapping[str, Any]] = None,
        contact_tolerance: float = 0.05,
        name: str = "imported",
        base_dir: Union[str, "os.PathLike[str]", None] = None,
    ) -> "Packing":
        """Particles from elsewhere, ``centers`` (n, 2) or (n, 3) and ``radii`` (n,),
        measured in the container ``domain`` (a ``[domain]`` table)."""

def pack(
    scenario: Union[str, "os.PathLike[str]", Mapping[str, Any], None] = None,
    overrides: Optional[Sequence[str]] = None,
    *,
    base_dir: Union[str, "os.PathLike[str]", None] = None,
    progress: Optional[Callable[[int, int, str], Any]] = None,
    max_particles: Optional[int] = None,
) -> Packing:
    """Pack a scenario (path, dict or None for the default) with ``KEY=VALUE`` overrides;
    ``progress(done, total, phase)`` is called while packing."""

def report(run_dir: Union[str, "os.PathLike[str]"], out: Union[str, "os.PathLike[str]", None] = None) -> List[Path]:
    """The pictures of a finished run folder; their paths."""

def tile_plan(
    scenario: Any = None, overrides: Optional[List[str]] = None, *, base_dir: Optional[str] = None
) -> Dict[str, Any]: ...
def pack_tile(
    scenario: Any, out: str, tile: int, overrides: Optional[List[str]] = None, *, base_dir: Optional[str] = None
) -> Optional[int]: ...
def merge_tiles(
    scenario: Any,
    out: str,
    overrides: Optional[List[str]] = None,
    *,
    base_dir: Optional[str] = None,
    workers: Optional[int] = None,
) -> List[Path]: ...
def run_tiles_local(
    scenario: Any,
    out: str,
    overrides: Optional[List[str]] = None,
    *,
    base_dir: Optional[str] = None,
    workers: Optional[int] = None,
) -> List[Path]: ...
