"""Trajectories and how they differ: pure pandas and numpy, knowing nothing
of files, Rerun or the engines that flew them.

  trajectory   the contract every engine's trajectory meets (columns, units)
  differences  trajectory differences of a pair, same-point model
               differences along one trajectory, metrics
  identity     the t = 0 identity check of afrc against jsbsim
  tolerances   a case's tolerances judged on its metrics
  nesc         the NESC check-case data and each engine against the SIMs
"""

from harness.compare.differences import (
    DIFFERENCE_QUANTITIES, GEODESY_METHODS, GRAVITY_MODELS, GRAVITY_PAIRS, common_times, metrics, model_differences,
    trajectory_differences, wide,
)

__all__ = [
    "DIFFERENCE_QUANTITIES", "GEODESY_METHODS", "GRAVITY_MODELS", "GRAVITY_PAIRS", "common_times", "metrics",
    "model_differences", "trajectory_differences", "wide",
]
