"""Trajectories and how they differ: pure pandas and numpy, knowing nothing
of files, Rerun or the engines that flew them.

  trajectory   the contract every engine's trajectory meets (columns, units)
  differences  trajectory differences of a pair, same-point model
               differences along one trajectory, metrics
  identity     the t = 0 identity check of afrc against jsbsim
  tolerances   a case's tolerances judged on its metrics
  nesc         the NESC check-case data and each engine against the SIMs
"""

import importlib

__all__ = [
    "DIFFERENCE_QUANTITIES", "GEODESY_METHODS", "GRAVITY_MODELS", "GRAVITY_PAIRS", "common_times", "metrics",
    "model_differences", "trajectory_differences", "wide",
]


def __getattr__(name: str):
    """The names of harness.compare.differences, imported at first use
    (PEP 562): a module of this package alone (tolerances, for `harness
    check`) costs no pandas."""
    if name in __all__:
        value = globals()[name] = getattr(importlib.import_module("harness.compare.differences"), name)
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
