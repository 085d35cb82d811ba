"""Visual-servoing control laws: plain functions and the LeafSystems that wrap them."""

from drake_vs.control.deguchi import DeguchiController, deguchi_velocity
from drake_vs.control.hybrid import HybridController, hybrid_velocity
from drake_vs.control.ibvs import IbvsController, ibvs_velocity
from drake_vs.control.partitioned import PartitionedController, partitioned_velocity
from drake_vs.control.pbvs import PbvsController, pbvs_velocity
from drake_vs.control.shortest_path import ShortestPathController, shortest_path_velocity
from drake_vs.control.two_and_half_d import TwoAndHalfDController, two_and_half_d_velocity

__all__ = [
    "DeguchiController",
    "HybridController",
    "IbvsController",
    "PartitionedController",
    "PbvsController",
    "ShortestPathController",
    "TwoAndHalfDController",
    "deguchi_velocity",
    "hybrid_velocity",
    "ibvs_velocity",
    "partitioned_velocity",
    "pbvs_velocity",
    "shortest_path_velocity",
    "two_and_half_d_velocity",
]
