<?xml version="1.0"?>
<!--
  NESC check-case brick with rate damping, case 3 of NASA/TM-2015-218675.
  Source: NESC DAVE-ML models brick_inertia.dml and brick_aero.dml (Bruce
  Jackson, NASA LaRC, Mod C 2013-04-19; US Government work):
    a standard US face brick, 8 x 4 x 2.25 in;
    mass 0.155404754 slug; Ixx, Iyy, Izz = 0.00189422, 0.006211019,
    0.007194665 slug ft^2; no products of inertia; CG at the moment
    reference centre;
    S = 0.22222 ft^2, b = 0.33333 ft, cbar = 0.66667 ft;
    Cl = Clp p b/(2V), Cm = Cmq q cbar/(2V), Cn = Cnr r b/(2V) with
    Clp = Cmq = Cnr = -1 per rad (Clr = Cnp = 0) and V >= 0.5 ft/s
    (brick_aero.dml: trueAirspeed minValue 0.5);
    CD = 0 in case 3 (the DAVE-ML file has 0.01; the TM sets it to 0);
    CL = CY = 0.
  The rates are the body rates relative to the air mass
  (velocities/p|q|r-aero-rad_sec), the rates an aerodynamic damping
  derivative multiplies.
-->
<fdm_config name="nesc_brick_damped" version="2.0" release="PRODUCTION">
  <fileheader>
    <author>harness project, from NESC DAVE-ML brick models</author>
    <description>NESC 6-DOF check-case brick, Clp = Cmq = Cnr = -1, CD = 0 (case 3)</description>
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

  <aerodynamics>
    <function name="aero/brick/v-clamped-fps">
      <description>V of brick_aero.dml, with its minValue 0.5 ft/s</description>
      <max>
        <property>velocities/vt-fps</property>
        <value> 0.5 </value>
      </max>
    </function>
    <axis name="ROLL">
      <function name="aero/moment/roll_damping_lbsft">
        <description>qbar S b Clp p b / (2 V), Clp = -1</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <value> -1.0 </value>
          <quotient>
            <product>
              <property>velocities/p-aero-rad_sec</property>
              <property>metrics/bw-ft</property>
            </product>
            <product>
              <value> 2.0 </value>
              <property>aero/brick/v-clamped-fps</property>
            </product>
          </quotient>
        </product>
      </function>
    </axis>
    <axis name="PITCH">
      <function name="aero/moment/pitch_damping_lbsft">
        <description>qbar S cbar Cmq q cbar / (2 V), Cmq = -1</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <value> -1.0 </value>
          <quotient>
            <product>
              <property>velocities/q-aero-rad_sec</property>
              <property>metrics/cbarw-ft</property>
            </product>
            <product>
              <value> 2.0 </value>
              <property>aero/brick/v-clamped-fps</property>
            </product>
          </quotient>
        </product>
      </function>
    </axis>
    <axis name="YAW">
      <function name="aero/moment/yaw_damping_lbsft">
        <description>qbar S b Cnr r b / (2 V), Cnr = -1</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <value> -1.0 </value>
          <quotient>
            <product>
              <property>velocities/r-aero-rad_sec</property>
              <property>metrics/bw-ft</property>
            </product>
            <product>
              <value> 2.0 </value>
              <property>aero/brick/v-clamped-fps</property>
            </product>
          </quotient>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
