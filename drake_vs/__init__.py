"""drake_vs: visual servo control as Drake block diagrams.

Implements the shortest-path visual servoing laws of Kyrki, Kragic and Christensen
(IROS 2004) beside PBVS, on the benchmark tasks of Gans, Hutchinson and Corke (2003).
"""

from drake_vs.api import run_task
from drake_vs.config import ConfigError, Scenario, load_scenario
from drake_vs.simulate import RunResult, run

__all__ = ["ConfigError", "RunResult", "Scenario", "load_scenario", "run", "run_task"]
