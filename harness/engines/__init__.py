"""The engines, each turning a case into a trajectory (a DataFrame with the
columns of harness.compare.trajectory), listed with their capabilities in
harness.engines.registry: `afrc` (NASA/TP-2016-218956, the kernel in
harness.afrc), `reference` (ECI truth), `jsbsim` (JSBSim itself, in a child
process) and `flightpath` (the point-mass flight-path equations).  Light on
purpose: importing the package imports no engine."""

from harness.engines.registry import ENGINES, IDENTITY_PAIR, POINT_MASS_ENGINES, Engine, model_engine, pairs

__all__ = ["ENGINES", "IDENTITY_PAIR", "POINT_MASS_ENGINES", "Engine", "model_engine", "pairs"]
