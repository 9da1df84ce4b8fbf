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

from harness.vehicle.functions import ENGINE_PROPERTIES
from harness.vehicle.loader import load_vehicle
from harness.vehicle.model import Loads, Vehicle
from harness.vehicle.xml import VehicleError

__all__ = ["ENGINE_PROPERTIES", "Loads", "Vehicle", "VehicleError", "load_vehicle"]
