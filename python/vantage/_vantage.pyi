# Type stubs of the compiled module vantage._vantage (python/src/*.cpp); tests/test_stubs.py checks
# that every name and parameter here matches the module.
import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Box = Tuple[float, float, float, float, float, float]
"""(x0, y0, z0, x1, y1, z1), metres, as ``vantage score --roi``."""
ArrayLike = npt.ArrayLike
PathLike = Union[str, "os.PathLike[str]"]

class OccupancyMap:
    """Occupancy map (OctoMap octree) of the object's region of interest."""

    def __init__(self, *, resolution: float = 0.05) -> None: ...
    @staticmethod
    def load(path: PathLike) -> OccupancyMap: ...
    @staticmethod
    def from_cloud(
        points: ArrayLike,
        origin: Sequence[float] = (0.0, 0.0, 0.0),
        *,
        resolution: float = 0.05,
        max_range: float = -1.0,
        threads: int = 0,
    ) -> OccupancyMap: ...
    def insert_sweep(
        self,
        points: ArrayLike,
        origin: Sequence[float],
        *,
        void_directions: Optional[ArrayLike] = None,
        max_range: float = -1.0,
        clear_void_rays: bool = False,
        void_ray_range: float = 10.0,
        clear_through_roi: bool = False,
        threads: int = 0,
    ) -> None: ...
    def save(self, path: PathLike) -> None: ...
    @property
    def roi(self) -> Optional[Box]: ...
    @roi.setter
    def roi(self, box: Optional[Sequence[float]]) -> None: ...
    @property
    def resolution(self) -> float: ...
    @property
    def known_bounds(self) -> Optional[Box]: ...
    @property
    def leaf_count(self) -> int: ...
    @property
    def occupied_leaf_count(self) -> int: ...
    def probability(self, points: ArrayLike) -> npt.NDArray[np.float64]: ...
    def is_known(self, points: ArrayLike) -> npt.NDArray[np.bool_]: ...

class Scorer:
    """Information gain of scan candidates, as ``vantage score`` computes it."""

    def __init__(
        self,
        *,
        gain: str = "oa",
        model: str = "transparent",
        unknown_band: Optional[Tuple[float, float]] = None,
        frontier_weight: Optional[Tuple[float, float]] = None,
        endpoint_information: bool = False,
        incidence_weight: bool = False,
        roi: Optional[Sequence[float]] = None,
        step: float = 1.0,
        max_range: float = 20.0,
        min_visibility: float = 0.0001,
        threads: int = 0,
        kernel: str = "auto",
    ) -> None: ...
    def set_map(self, map: OccupancyMap) -> None: ...
    def score(
        self,
        candidates: ArrayLike,
        *,
        progress: Optional[Callable[[int, int], Any]] = None,
    ) -> Dict[str, npt.NDArray[Any]]:
        """Keys ``gain`` and ``gain_per_ray`` (float64) and ``rays`` (int64), one entry per candidate."""
    @property
    def options(self) -> Dict[str, Any]: ...
    @property
    def roi(self) -> Optional[Box]: ...

class Scene:
    """A simulated world: object, surroundings, ground, ROI and start pose."""

    @staticmethod
    def builtin(name: str) -> Scene: ...
    @staticmethod
    def load(path: PathLike) -> Scene: ...
    @staticmethod
    def builtin_names() -> List[str]: ...
    @property
    def name(self) -> str: ...
    @property
    def attribution(self) -> str: ...
    @property
    def roi(self) -> Box: ...
    @property
    def object_bounds(self) -> Box: ...
    @property
    def start_pose(self) -> Tuple[float, float, float]: ...
    def ground_height(self, x: float, y: float) -> float: ...

ScanCallback = Callable[[Dict[str, Any]], Optional[bool]]

def simulate(
    scene: Union[Scene, PathLike],
    *,
    config: Union[None, PathLike, Mapping[str, Any]] = None,
    gain: Optional[str] = None,
    planner: Optional[str] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    max_scans: Optional[int] = None,
    on_scan: Optional[ScanCallback] = None,
    **kwargs: Any,
) -> Dict[str, Any]: ...
def describe_config(
    *,
    config: Union[None, PathLike, Mapping[str, Any]] = None,
    gain: Optional[str] = None,
    planner: Optional[str] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    max_scans: Optional[int] = None,
    **kwargs: Any,
) -> str: ...
def read_point_cloud(path: PathLike) -> npt.NDArray[np.float32]: ...
