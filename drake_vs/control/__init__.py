"""Visual-servoing control laws: plain functions and the LeafSystems that wrap them."""

from drake_vs.control.hybrid import HybridController, hybrid_velocity
from drake_vs.control.pbvs import PbvsController, pbvs_velocity
from drake_vs.control.shortest_path import ShortestPathController, shortest_path_velocity

__all__ = [
    "HybridController",
    "PbvsController",
    "ShortestPathController",
    "hybrid_velocity",
    "pbvs_velocity",
    "shortest_path_velocity",
]
