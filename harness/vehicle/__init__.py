"""One JSBSim aircraft file for every engine: `load_vehicle(root, name)`
reads `root/aircraft/<name>/<name>.xml`, the very file JSBSim loads, into an
immutable `Vehicle` (harness.vehicle.loader).

  xml        the file read strictly, JSBSim's units and numbers, VehicleError
  cmath      math with C semantics
  functions  FGFunction / FGTable compiled into closures
  frames     the axis transforms of forces and moments, in JSBSim's order
  mass       mass properties as FGMassBalance forms them
  model      the Vehicle and its force plan
  loader     load_vehicle
  forces     ForceModel: the vehicle of one case as a function of the air data
  tape       the same functions compiled for the numba kernel
  check      JSBSim itself loads the file (harness check)
"""

import importlib

# Each name from its module on first use (PEP 562): the JSBSim children and
# `harness check` import harness.vehicle.check, which must not load the
# reader and numba with the package (0.42 s a process).
_EXPORTS = {
    "ENGINE_PROPERTIES": "harness.vehicle.functions",
    "load_vehicle": "harness.vehicle.loader",
    "Loads": "harness.vehicle.model",
    "Vehicle": "harness.vehicle.model",
    "VehicleError": "harness.vehicle.xml",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_EXPORTS[name]), name)
    globals()[name] = value
    return value
