<?xml version="1.0"?>
<!--
  NESC check-case sphere ("cannonball"), cases 4-10 of NASA/TM-2015-218675.
  Source: NESC DAVE-ML models cannonball_inertia.dml and cannonball_aero.dml
  (Bruce Jackson, NASA LaRC; US Government work):
    mass 1 slug; Ixx = Iyy = Izz = 3.6 slug ft^2; no products of inertia;
    S = 0.1963495 ft^2 (radius 3 in); CD = 0.1; CL = CY = Cl = Cm = Cn = 0.
  The CG, the aero reference point and the visual reference point coincide,
  so no moment transfer arises.
-->
<fdm_config name="nesc_sphere" version="2.0" release="PRODUCTION">
  <fileheader>
    <author>harness project, from NESC DAVE-ML cannonball models</author>
    <description>NESC 6-DOF check-case sphere, CD = 0.1</description>
  </fileheader>

  <metrics>
    <wingarea unit="FT2"> 0.1963495 </wingarea>
    <wingspan unit="FT"> 0.5 </wingspan>
    <chord unit="FT"> 0.5 </chord>
    <location name="AERORP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="EYEPOINT" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="VRP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </metrics>

  <mass_balance>
    <ixx unit="SLUG*FT2"> 3.6 </ixx>
    <iyy unit="SLUG*FT2"> 3.6 </iyy>
    <izz unit="SLUG*FT2"> 3.6 </izz>
    <ixy unit="SLUG*FT2"> 0 </ixy>
    <ixz unit="SLUG*FT2"> 0 </ixz>
    <iyz unit="SLUG*FT2"> 0 </iyz>
    <!-- 1 slug.  JSBSim divides a weight in LBS by its slugtolb = 32.174049
         (FGJSBBase); it reads unit="SLUG" with another factor (0.99999978
         slug), so the weight is given in LBS. -->
    <emptywt unit="LBS"> 32.174049 </emptywt>
    <location name="CG" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>

  <ground_reactions/>
  <propulsion/>

  <aerodynamics>
    <axis name="DRAG">
      <function name="aero/force/drag_lbs">
        <description>Drag = qbar * S * CD, CD = 0.1 (cannonball_aero.dml)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <value> 0.1 </value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
