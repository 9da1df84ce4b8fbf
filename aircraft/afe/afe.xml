<?xml version="1.0"?>
<!--
  Aeroassisted Flight Experiment (AFE) as a particle, from Miele, Zhao and
  Lee, "Optimal Trajectories for the Aeroassisted Flight Experiment, Part 1"
  (Rice University Aero-Astronautics Report 238, 1989; NASA-CR-186134),
  section 8.4, eqs. (67):
    m = 1678.2918 kg, S = 14.314 m^2, alpha = 17 deg (held),
    CL = -0.370696, CD = 1.31452, independent of Mach and Reynolds number;
    the spacecraft is steered by its bank angle alone.
  The coefficients hold at alpha = 17 deg only: the file does not read
  alpha.  Point-mass engines (flightpath, reference in point-mass mode) set
  alpha and the bank from the case's [point_mass] table.
  Mass and area in the report's own units: JSBSim converts KG and M2
  (FGXMLElement: 1 kg = 1/0.45359237 lb, 1 m = 3.2808399 ft).
  Inertia: NOT from the report (a particle has none); a thin disk of the
  AFE's 14 ft (4.27 m) aerobrake diameter, I = m R^2 / 2 about x and
  m R^2 / 4 about y and z, only so that JSBSim loads the file; no engine
  that flies this vehicle uses it.
-->
<fdm_config name="afe" version="2.0" release="PRODUCTION">
  <fileheader>
    <author>harness project, from Miele, Zhao and Lee 1989, eqs. (67)</author>
    <description>AFE particle: CL = -0.370696, CD = 1.31452 at alpha 17 deg</description>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 14.314 </wingarea>
    <wingspan unit="FT"> 14.0 </wingspan>
    <chord unit="FT"> 14.0 </chord>
    <location name="AERORP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="EYEPOINT" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="VRP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </metrics>

  <mass_balance>
    <ixx unit="SLUG*FT2"> 2818.0 </ixx>
    <iyy unit="SLUG*FT2"> 1409.0 </iyy>
    <izz unit="SLUG*FT2"> 1409.0 </izz>
    <ixy unit="SLUG*FT2"> 0 </ixy>
    <ixz unit="SLUG*FT2"> 0 </ixz>
    <iyz unit="SLUG*FT2"> 0 </iyz>
    <emptywt unit="KG"> 1678.2918 </emptywt>
    <location name="CG" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>

  <ground_reactions/>
  <propulsion/>

  <aerodynamics>
    <axis name="DRAG">
      <function name="aero/force/drag_lbs">
        <description>Drag = qbar S CD, CD = 1.31452 (Miele eq. (67e))</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <value> 1.31452 </value>
        </product>
      </function>
    </axis>
    <axis name="LIFT">
      <function name="aero/force/lift_lbs">
        <description>Lift = qbar S CL, CL = -0.370696 (Miele eq. (67d))</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <value> -0.370696 </value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
