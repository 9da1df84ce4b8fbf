<?xml version="1.0"?>
<!--
  NESC check-case brick without aerodynamics, case 2 of NASA/TM-2015-218675.
  Source: NESC DAVE-ML models brick_inertia.dml and brick_aero.dml (Bruce
  Jackson, NASA LaRC, Mod C 2013-04-19; US Government work):
    a standard US face brick, 8 x 4 x 2.25 in;
    mass 0.155404754 slug; Ixx, Iyy, Izz = 0.00189422, 0.006211019,
    0.007194665 slug ft^2; no products of inertia; CG at the moment
    reference centre;
    S = 0.22222 ft^2, b = 0.33333 ft, cbar = 0.66667 ft;
    case 2 has no aerodynamic force or moment at all (the damping and the
    CD = 0.01 of brick_aero.dml are not used).
-->
<fdm_config name="nesc_brick" version="2.0" release="PRODUCTION">
  <fileheader>
    <author>harness project, from NESC DAVE-ML brick models</author>
    <description>NESC 6-DOF check-case brick, no aerodynamics (case 2)</description>
  </fileheader>

  <metrics>
    <wingarea unit="FT2"> 0.22222 </wingarea>
    <wingspan unit="FT"> 0.33333 </wingspan>
    <chord unit="FT"> 0.66667 </chord>
    <location name="AERORP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="EYEPOINT" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="VRP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </metrics>

  <mass_balance>
    <ixx unit="SLUG*FT2"> 0.00189422 </ixx>
    <iyy unit="SLUG*FT2"> 0.006211019 </iyy>
    <izz unit="SLUG*FT2"> 0.007194665 </izz>
    <ixy unit="SLUG*FT2"> 0 </ixy>
    <ixz unit="SLUG*FT2"> 0 </ixz>
    <iyz unit="SLUG*FT2"> 0 </iyz>
    <!-- 0.155404754 slug: JSBSim divides a weight in LBS by its slugtolb =
         32.174049 (FGJSBBase); 5.000000170028946 / 32.174049 gives the
         mass to the last bit. -->
    <emptywt unit="LBS"> 5.000000170028946 </emptywt>
    <location name="CG" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>

  <ground_reactions/>
  <propulsion/>

  <aerodynamics/>
</fdm_config>
