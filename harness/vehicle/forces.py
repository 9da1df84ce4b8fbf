"""The vehicle file as a function of the air data and time, for one case:
every property the file reads comes from the engine's air data
(harness.models.air_data) or from one of the case's open-loop inputs."""

from __future__ import annotations

from harness.case import Case
from harness.models.air_data import AIR_PROPERTIES, AirData
from harness.vehicle.model import Vehicle
from harness.vehicle.xml import VehicleError


class ForceModel:
    """The vehicle file as a function of the air data and time: every
    property the file reads comes from the air data or from a case input."""

    def __init__(self, case: Case, vehicle: Vehicle):
        scheduled = {s.property: s for s in case.inputs}
        self.vehicle = vehicle
        self.air = []
        self.schedules = [(s.property, s.at) for s in case.inputs]
        for name in vehicle.input_properties:
            if name in scheduled:
                continue
            if name in AIR_PROPERTIES:
                self.air.append((name, AIR_PROPERTIES[name]))
            elif name not in vehicle.declared_properties:
                raise VehicleError(vehicle.path, f"reads property {name!r}, which neither the engines (air data) nor the case's [[inputs]] supply")

    def properties(self, air: AirData) -> dict:
        props = {name: get(air) for name, get in self.air}
        for name, at in self.schedules:
            props[name] = at(air.t_s)
        return props

    def __call__(self, air: AirData):
        F, M = self.vehicle.forces_moments(self.properties(air))
        return (float(F[0]), float(F[1]), float(F[2]), float(M[0]), float(M[1]), float(M[2]))

    def loads(self, air: AirData):
        """Aerodynamic and external parts apart (harness.vehicle.Loads), for
        the trajectory columns."""
        return self.vehicle.loads(self.properties(air))
