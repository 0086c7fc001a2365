"""Vantage: information-gain Next-Best-View planning for active 3-D mapping.

The engine of the ``vantage`` program, for Python and numpy:

- ``OccupancyMap``: the octree map, read from ``.bt`` / ``.ot`` files or built from point arrays;
- ``Scorer``: the information gain of scan candidates, as ``vantage score`` computes it;
- ``Scene`` and ``simulate``: the simulated worlds and whole missions on them, as ``vantage simulate``.

Errors are raised as ``ValueError`` (bad input) and ``OSError`` (files), with the messages the
program prints.
"""

from ._vantage import (
    OccupancyMap,
    Scene,
    Scorer,
    __version__,
    describe_config,
    read_point_cloud,
    simulate,
)

__all__ = [
    "OccupancyMap",
    "Scene",
    "Scorer",
    "__version__",
    "describe_config",
    "read_point_cloud",
    "simulate",
]
