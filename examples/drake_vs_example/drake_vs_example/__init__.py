"""An example of a control law and a pose estimator from outside drake-vs (docs/own-law.md):
``DoubleGainPbvs``, PBVS at twice the gain it is given, and ``ExampleFiore``, Fiore's (2001)
pose estimator. Both are registered as entry points (``double-gain-pbvs``,
``example-fiore``) in this package's pyproject.toml."""

from drake_vs_example.estimators import ExampleFiore, example_fiore_pose
from drake_vs_example.laws import DoubleGainPbvs, double_gain_pbvs_velocity

__all__ = ["DoubleGainPbvs", "ExampleFiore", "double_gain_pbvs_velocity", "example_fiore_pose"]
