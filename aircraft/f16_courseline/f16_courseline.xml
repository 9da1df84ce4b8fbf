<?xml version="1.0"?>
<!--
  f16_courseline: written by `harness import-daveml` (harness.daveml.jsbsim) from
  the DAVE-ML (ANSI/AIAA S-119) models
    aircraft/f16/daveml/F16_aero.dml: F-16 Subsonic Aerodynamics Model (a la Garza), Mod P, 2013-10-21, sha256 82796577b989b5f3becb7d13430ff6c619b3ecd2e642a6427b743658fb177e51
    aircraft/f16/daveml/F16_prop.dml: F-16 propulsion model (a la Stevens & Lewis), Initial version, sha256 e5fd7772e5c05cdac666c94febbe4cb50139418b26045affd92dbd198f2215c6
    aircraft/f16/daveml/F16_inertia.dml: F-16 inertia model (a la Stevens & Lewis), Initial version, sha256 e11d4eba5b158d24db7034bd85682ad0b896dd2f3172f007ca3d6d6d4e693c4a
    aircraft/f16/daveml/F16_control.dml: F-16 simple control system, Revision F, 2013-10-22, sha256 bca7789dde61b741de69f697ce8799ee666214d0e1fa203973523774fc3a969b
    aircraft/f16_courseline/F16_courseline.dml: Courseline navigator for the NESC F-16, 1, sha256 b065e2f86c76e8d8b74de44a4f3b732d27ae4c337b3edd65fbc830336ac6d703
  Inputs fixed: F16_inertia.CG_PCT_MAC = 25.0.  Constants made inputs: F16_control.trimmedAlpha, F16_control.trimmedTheta.
  Each DAVE-ML variable is the property daveml/<file>/<varID>; inputs a case sets:
    daveml/F16_control/input/apOn: autopilotOn_disc
    daveml/F16_control/input/sasOn: stabilityAugmentationOn_disc
    daveml/F16_control/input/trimmedAlpha: designAngleOfAttack
    daveml/F16_control/input/altCmd: altitudeMslCommand
    daveml/F16_control/input/trimmedTheta: designEulerAngle_Pitch
    daveml/F16_control/input/keasCmd: equivalentAirspeedCommand
    daveml/F16_control/input/longStk: pilotControl_long
    daveml/F16_control/input/longStkTrim: trimmedPilotControl_long
    daveml/F16_control/input/baseChiCmd: trueBaseCourseCommand
    daveml/F16_courseline/input/bias_ft: lateralDeviationBias
    daveml/F16_courseline/input/course_deg: courselineTrueCourse
    daveml/F16_courseline/input/refLon_deg: courselineReferenceLongitude
    daveml/F16_courseline/input/refLat_deg: courselineReferenceLatitude
    daveml/F16_control/input/latStk: pilotControl_lat
    daveml/F16_control/input/pedal: pilotControl_yaw
    daveml/F16_control/input/throttle: pilotControl_throttle
    daveml/F16_control/input/throttleTrim: trimmedPilotControl_throttle
  Do not edit: convert again (harness.daveml.jsbsim states the rules).
-->
<fdm_config name="f16_courseline" version="2.0" release="ALPHA">
  <fileheader>
    <author>harness import-daveml</author>
    <description>F-16 Subsonic Aerodynamics Model (a la Garza), F-16 propulsion model (a la Stevens &amp; Lewis), F-16 inertia model (a la Stevens &amp; Lewis), F-16 simple control system, Courseline navigator for the NESC F-16</description>
  </fileheader>

  <metrics>
    <wingarea unit="FT2"> 300.0 </wingarea>
    <wingspan unit="FT"> 30.0 </wingspan>
    <chord unit="FT"> 11.32 </chord>
    <location name="AERORP" unit="IN"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </metrics>

  <!-- S-119 products of inertia are the integrals of x y, z x, y z dm in body axes;
       negated_crossproduct_inertia="false" takes JSBSim's as those integrals in the
       structural frame (x and z reversed): ixy and iyz change sign, ixz does not. -->
  <mass_balance negated_crossproduct_inertia="false">
    <ixx unit="SLUG*FT2"> 9496.0 </ixx>
    <iyy unit="SLUG*FT2"> 55814.0 </iyy>
    <izz unit="SLUG*FT2"> 63100.0 </izz>
    <ixy unit="SLUG*FT2"> 0.0 </ixy>
    <ixz unit="SLUG*FT2"> 982.0 </ixz>
    <iyz unit="SLUG*FT2"> 0.0 </iyz>
    <!-- totalMass 637.1595 slug as JSBSim's weight (JSBSim's unit="SLUG" is not a slug) -->
    <emptywt unit="LBS"> 20500.0009738155 </emptywt>
    <location name="CG" unit="IN"> <x> -13.584000000000001 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </mass_balance>

  <ground_reactions/>
  <propulsion/>

  <external_reactions>
    <force name="thrustBodyForce_X" frame="BODY">
      <function><property>daveml/F16_prop/FEX</property></function>
      <location unit="IN"> <x> -13.584000000000001 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
      <direction> <x> 1 </x> <y> 0 </y> <z> 0 </z> </direction>
    </force>
    <force name="thrustBodyForce_Y" frame="BODY">
      <function><property>daveml/F16_prop/FEY</property></function>
      <location unit="IN"> <x> -13.584000000000001 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
      <direction> <x> 0 </x> <y> 1 </y> <z> 0 </z> </direction>
    </force>
    <force name="thrustBodyForce_Z" frame="BODY">
      <function><property>daveml/F16_prop/FEZ</property></function>
      <location unit="IN"> <x> -13.584000000000001 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
      <direction> <x> 0 </x> <y> 0 </y> <z> 1 </z> </direction>
    </force>
    <moment name="thrustBodyMoment_Roll" frame="BODY">
      <function><property>daveml/F16_prop/TEL</property></function>
      <direction> <x> 1 </x> <y> 0 </y> <z> 0 </z> </direction>
    </moment>
    <moment name="thrustBodyMoment_Pitch" frame="BODY">
      <function><property>daveml/F16_prop/TEM</property></function>
      <direction> <x> 0 </x> <y> 1 </y> <z> 0 </z> </direction>
    </moment>
    <moment name="thrustBodyMoment_Yaw" frame="BODY">
      <function><property>daveml/F16_prop/TEN</property></function>
      <direction> <x> 0 </x> <y> 0 </y> <z> 1 </z> </direction>
    </moment>
  </external_reactions>

  <aerodynamics>
    <property value="0.0">daveml/F16_control/input/apOn</property>
    <property value="0.0">daveml/F16_control/input/sasOn</property>
    <property value="2.653813535191715">daveml/F16_control/input/trimmedAlpha</property>
    <property value="0.0">daveml/F16_control/input/altCmd</property>
    <property value="2.653813535191715">daveml/F16_control/input/trimmedTheta</property>
    <property value="0.0">daveml/F16_control/input/keasCmd</property>
    <property value="0.0">daveml/F16_control/input/longStk</property>
    <property value="0.1296382327486013">daveml/F16_control/input/longStkTrim</property>
    <property value="0.0">daveml/F16_control/input/baseChiCmd</property>
    <property value="0.0">daveml/F16_courseline/input/bias_ft</property>
    <property value="45.0">daveml/F16_courseline/input/course_deg</property>
    <property value="-75.6744444444">daveml/F16_courseline/input/refLon_deg</property>
    <property value="36.0191666667">daveml/F16_courseline/input/refLat_deg</property>
    <property value="0.0">daveml/F16_control/input/latStk</property>
    <property value="0.0">daveml/F16_control/input/pedal</property>
    <property value="0.0">daveml/F16_control/input/throttle</property>
    <property value="0.1390191130965607">daveml/F16_control/input/throttleTrim</property>
    <function name="daveml/F16_aero/vt">
      <description>trueAirspeed [ft_s]</description>
      <max><value>0.1</value><property>velocities/vt-fps</property></max>
    </function>
    <function name="daveml/F16_aero/alpha">
      <description>angleOfAttack [deg]</description>
      <property>aero/alpha-deg</property>
    </function>
    <function name="daveml/F16_aero/beta">
      <description>angleOfSideslip [deg]</description>
      <property>aero/beta-deg</property>
    </function>
    <function name="daveml/F16_aero/p">
      <description>bodyAngularRate_Roll [rad_s]</description>
      <property>velocities/p-aero-rad_sec</property>
    </function>
    <function name="daveml/F16_aero/q">
      <description>bodyAngularRate_Pitch [rad_s]</description>
      <property>velocities/q-aero-rad_sec</property>
    </function>
    <function name="daveml/F16_aero/r">
      <description>bodyAngularRate_Yaw [rad_s]</description>
      <property>velocities/r-aero-rad_sec</property>
    </function>
    <function name="daveml/F16_control/apOn">
      <description>autopilotOn_disc [nd]</description>
      <property>daveml/F16_control/input/apOn</property>
    </function>
    <function name="daveml/F16_control/sasOn">
      <description>stabilityAugmentationOn_disc [nd]</description>
      <property>daveml/F16_control/input/sasOn</property>
    </function>
    <function name="daveml/F16_control/fsasOn">
      <description>forceStabAugOn_disc [nd]</description>
      <sum><property>daveml/F16_control/sasOn</property><property>daveml/F16_control/apOn</property></sum>
    </function>
    <function name="daveml/F16_control/alpha">
      <description>angleOfAttack [deg]</description>
      <property>aero/alpha-deg</property>
    </function>
    <function name="daveml/F16_control/trimmedAlpha">
      <description>designAngleOfAttack [deg]</description>
      <property>daveml/F16_control/input/trimmedAlpha</property>
    </function>
    <function name="daveml/F16_control/deltaAlpha">
      <description>disturbedAngleOfAttack [deg]</description>
      <difference><property>daveml/F16_control/alpha</property><property>daveml/F16_control/trimmedAlpha</property></difference>
    </function>
    <function name="daveml/F16_control/theta">
      <description>eulerAngle_Pitch [deg]</description>
      <todegrees><property>attitude/theta-rad</property></todegrees>
    </function>
    <function name="daveml/F16_control/altCmd">
      <description>altitudeMslCommand [ft]</description>
      <property>daveml/F16_control/input/altCmd</property>
    </function>
    <function name="daveml/F16_control/altMsl">
      <description>altitudeMsl [ft]</description>
      <property>position/geod-alt-ft</property>
    </function>
    <function name="daveml/F16_control/altErr">
      <description>autopilotAltitudeError [ft]</description>
      <difference><property>daveml/F16_control/altMsl</property><property>daveml/F16_control/altCmd</property></difference>
    </function>
    <function name="daveml/F16_control/thetaCmdAltErrGain">
      <description>autopilotAltErrorFeedbackGain [deg_ft]</description>
      <value>-0.05</value>
    </function>
    <function name="daveml/F16_control/deltaThetaCmd">
      <description>autopilotDeltaPitchCmd [deg]</description>
      <min><value>5.0</value><max><value>-5.0</value><product><property>daveml/F16_control/altErr</property><property>daveml/F16_control/thetaCmdAltErrGain</property></product></max></min>
    </function>
    <function name="daveml/F16_control/trimmedTheta">
      <description>designEulerAngle_Pitch [deg]</description>
      <property>daveml/F16_control/input/trimmedTheta</property>
    </function>
    <function name="daveml/F16_control/thetaCmd">
      <description>autopilotPitchCmd [deg]</description>
      <sum><property>daveml/F16_control/deltaThetaCmd</property><property>daveml/F16_control/trimmedTheta</property></sum>
    </function>
    <function name="daveml/F16_control/thetaCmdSw">
      <description>switchedThetaCmd [deg]</description>
      <ifthen><gt><property>daveml/F16_control/apOn</property><value>0.5</value></gt><property>daveml/F16_control/thetaCmd</property><property>daveml/F16_control/trimmedTheta</property></ifthen>
    </function>
    <function name="daveml/F16_control/deltaTheta">
      <description>disturbedEulerAngle_pitch [deg]</description>
      <difference><property>daveml/F16_control/theta</property><property>daveml/F16_control/thetaCmdSw</property></difference>
    </function>
    <function name="daveml/F16_control/Vequiv">
      <description>equivalentAirspeed [nmi_h]</description>
      <product><property>velocities/vt-fps</property><sqrt><quotient><property>atmosphere/rho-slugs_ft3</property><value>0.0023768924</value></quotient></sqrt><value>0.5924838012958964</value></product>
    </function>
    <function name="daveml/F16_control/keasCmd">
      <description>equivalentAirspeedCommand [nmi_h]</description>
      <property>daveml/F16_control/input/keasCmd</property>
    </function>
    <function name="daveml/F16_control/trimmedKEAS">
      <description>designEquivalentAirspeed [nim_h]</description>
      <value>287.8088596053291</value>
    </function>
    <function name="daveml/F16_control/keasCmdSw">
      <description>switchedKEAScmd [nmi_h]</description>
      <ifthen><gt><property>daveml/F16_control/apOn</property><value>0.5</value></gt><property>daveml/F16_control/keasCmd</property><property>daveml/F16_control/trimmedKEAS</property></ifthen>
    </function>
    <function name="daveml/F16_control/deltaVequiv">
      <description>disturbedEquivalentAirspeed [nmi_h]</description>
      <difference><property>daveml/F16_control/Vequiv</property><property>daveml/F16_control/keasCmdSw</property></difference>
    </function>
    <function name="daveml/F16_control/longLQR11">
      <description>longLQR_gain_matrix_11 [h_nmi]</description>
      <value>-0.063009074230494</value>
    </function>
    <function name="daveml/F16_control/longLQR12">
      <description>longLQR_gain_matrix_12 [_deg]</description>
      <value>0.113230403179271</value>
    </function>
    <function name="daveml/F16_control/longLQR13">
      <description>longLQR_gain_matrix_13 [s_r]</description>
      <value>10.113432224566077</value>
    </function>
    <function name="daveml/F16_control/longLQR14">
      <description>longLQR_gain_matrix_14 [_deg]</description>
      <value>3.154983341632913</value>
    </function>
    <function name="daveml/F16_control/qb">
      <description>bodyAngularRate_Pitch [rad_s]</description>
      <property>velocities/q-aero-rad_sec</property>
    </function>
    <function name="daveml/F16_control/longLQR">
      <description>deltaLongLQR [frac]</description>
      <product><value>-1.0</value><sum><product><property>daveml/F16_control/longLQR11</property><property>daveml/F16_control/deltaVequiv</property></product><product><property>daveml/F16_control/longLQR12</property><property>daveml/F16_control/deltaAlpha</property></product><product><property>daveml/F16_control/longLQR13</property><property>daveml/F16_control/qb</property></product><product><property>daveml/F16_control/longLQR14</property><property>daveml/F16_control/deltaTheta</property></product></sum></product>
    </function>
    <function name="daveml/F16_control/longLQRsw">
      <description>switchedDeltaLongLQR [frac]</description>
      <ifthen><gt><property>daveml/F16_control/fsasOn</property><value>0.5</value></gt><property>daveml/F16_control/longLQR</property><value>0.0</value></ifthen>
    </function>
    <function name="daveml/F16_control/longStk">
      <description>pilotControl_long [frac]</description>
      <min><value>1.0</value><max><value>-1.0</value><property>daveml/F16_control/input/longStk</property></max></min>
    </function>
    <function name="daveml/F16_control/longStkSw">
      <description>switchedPilotControl_long [frac]</description>
      <ifthen><lt><property>daveml/F16_control/apOn</property><value>0.5</value></lt><property>daveml/F16_control/longStk</property><value>0.0</value></ifthen>
    </function>
    <function name="daveml/F16_control/longStkTrim">
      <description>trimmedPilotControl_long [frac]</description>
      <property>daveml/F16_control/input/longStkTrim</property>
    </function>
    <function name="daveml/F16_control/totLongStk">
      <description>totalLongCmd [frac]</description>
      <min><value>1.0</value><max><value>-1.0</value><sum><property>daveml/F16_control/longStkTrim</property><property>daveml/F16_control/longStkSw</property><property>daveml/F16_control/longLQRsw</property></sum></max></min>
    </function>
    <function name="daveml/F16_control/el">
      <description>elevatorDeflection [deg] (output)</description>
      <product><value>-25.0</value><property>daveml/F16_control/totLongStk</property></product>
    </function>
    <function name="daveml/F16_aero/el">
      <description>elevatorDeflection [deg]</description>
      <property>daveml/F16_control/el</property>
    </function>
    <function name="daveml/F16_control/beta">
      <description>angleOfSideslip [deg]</description>
      <property>aero/beta-deg</property>
    </function>
    <function name="daveml/F16_control/phi">
      <description>eulerAngle_Roll [deg]</description>
      <todegrees><property>attitude/phi-rad</property></todegrees>
    </function>
    <function name="daveml/F16_control/baseChiCmd">
      <description>trueBaseCourseCommand [deg]</description>
      <property>daveml/F16_control/input/baseChiCmd</property>
    </function>
    <function name="daveml/F16_control/chiCmdYErrGain">
      <description>autopilotLatOffsetErrorFeedbackGain [deg_ft]</description>
      <value>-0.01</value>
    </function>
    <function name="daveml/F16_courseline/bias_ft">
      <description>lateralDeviationBias [ft]</description>
      <property>daveml/F16_courseline/input/bias_ft</property>
    </function>
    <function name="daveml/F16_courseline/course_deg">
      <description>courselineTrueCourse [deg]</description>
      <property>daveml/F16_courseline/input/course_deg</property>
    </function>
    <function name="daveml/F16_courseline/alt_ft">
      <description>altitudeMsl [ft]</description>
      <property>position/geod-alt-ft</property>
    </function>
    <function name="daveml/F16_courseline/lon_deg">
      <description>geLongitude [deg]</description>
      <todegrees><property>position/long-gc-rad</property></todegrees>
    </function>
    <function name="daveml/F16_courseline/refLon_deg">
      <description>courselineReferenceLongitude [deg]</description>
      <property>daveml/F16_courseline/input/refLon_deg</property>
    </function>
    <function name="daveml/F16_courseline/dLon_rad">
      <description>longitudeDifference [rad]</description>
      <atan2><sin><product><difference><property>daveml/F16_courseline/lon_deg</property><property>daveml/F16_courseline/refLon_deg</property></difference><quotient><value>3.141592653589793</value><value>180.0</value></quotient></product></sin><cos><product><difference><property>daveml/F16_courseline/lon_deg</property><property>daveml/F16_courseline/refLon_deg</property></difference><quotient><value>3.141592653589793</value><value>180.0</value></quotient></product></cos></atan2>
    </function>
    <function name="daveml/F16_courseline/lat_deg">
      <description>geLatitude [deg]</description>
      <todegrees><property>position/lat-geod-rad</property></todegrees>
    </function>
    <function name="daveml/F16_courseline/refLat_deg">
      <description>courselineReferenceLatitude [deg]</description>
      <property>daveml/F16_courseline/input/refLat_deg</property>
    </function>
    <function name="daveml/F16_courseline/meanLat_rad">
      <description>meanLatitude [rad]</description>
      <product><sum><property>daveml/F16_courseline/lat_deg</property><property>daveml/F16_courseline/refLat_deg</property></sum><quotient><value>3.141592653589793</value><value>360.0</value></quotient></product>
    </function>
    <function name="daveml/F16_courseline/w2">
      <description>ellipsoidW2 [nd]</description>
      <difference><value>1.0</value><product><value>0.00669437999014</value><pow><sin><property>daveml/F16_courseline/meanLat_rad</property></sin><value>2.0</value></pow></product></difference>
    </function>
    <function name="daveml/F16_courseline/rN_ft">
      <description>primeVerticalRadius [ft]</description>
      <quotient><value>20925646.325459</value><pow><property>daveml/F16_courseline/w2</property><value>0.5</value></pow></quotient>
    </function>
    <function name="daveml/F16_courseline/dE_ft">
      <description>eastDisplacement [ft]</description>
      <product><sum><property>daveml/F16_courseline/rN_ft</property><property>daveml/F16_courseline/alt_ft</property></sum><cos><property>daveml/F16_courseline/meanLat_rad</property></cos><property>daveml/F16_courseline/dLon_rad</property></product>
    </function>
    <function name="daveml/F16_courseline/rM_ft">
      <description>meridianRadius [ft]</description>
      <quotient><product><value>20925646.325459</value><difference><value>1.0</value><value>0.00669437999014</value></difference></product><pow><property>daveml/F16_courseline/w2</property><value>1.5</value></pow></quotient>
    </function>
    <function name="daveml/F16_courseline/dN_ft">
      <description>northDisplacement [ft]</description>
      <product><sum><property>daveml/F16_courseline/rM_ft</property><property>daveml/F16_courseline/alt_ft</property></sum><difference><property>daveml/F16_courseline/lat_deg</property><property>daveml/F16_courseline/refLat_deg</property></difference><quotient><value>3.141592653589793</value><value>180.0</value></quotient></product>
    </function>
    <function name="daveml/F16_courseline/latOffset">
      <description>lateralDeviationError [ft] (output)</description>
      <sum><difference><product><property>daveml/F16_courseline/dE_ft</property><cos><product><property>daveml/F16_courseline/course_deg</property><quotient><value>3.141592653589793</value><value>180.0</value></quotient></product></cos></product><product><property>daveml/F16_courseline/dN_ft</property><sin><product><property>daveml/F16_courseline/course_deg</property><quotient><value>3.141592653589793</value><value>180.0</value></quotient></product></sin></product></difference><property>daveml/F16_courseline/bias_ft</property></sum>
    </function>
    <function name="daveml/F16_control/latOffset">
      <description>lateralDeviationError [ft]</description>
      <property>daveml/F16_courseline/latOffset</property>
    </function>
    <function name="daveml/F16_control/deltaChiCmd">
      <description>autopilotCourseCorrection [deg]</description>
      <min><value>30.0</value><max><value>-30.0</value><product><property>daveml/F16_control/chiCmdYErrGain</property><property>daveml/F16_control/latOffset</property></product></max></min>
    </function>
    <function name="daveml/F16_control/chiCmd">
      <description>autopilotCourseCommand [deg]</description>
      <sum><property>daveml/F16_control/deltaChiCmd</property><property>daveml/F16_control/baseChiCmd</property></sum>
    </function>
    <function name="daveml/F16_control/psi">
      <description>eulerAngle_Yaw [deg]</description>
      <todegrees><property>attitude/psi-rad</property></todegrees>
    </function>
    <function name="daveml/F16_control/chiEst">
      <description>trackAngleEst [deg]</description>
      <sum><property>daveml/F16_control/beta</property><property>daveml/F16_control/psi</property></sum>
    </function>
    <function name="daveml/F16_control/chiErrUnwrapped">
      <description>autopilotTrackError [deg]</description>
      <difference><property>daveml/F16_control/chiEst</property><property>daveml/F16_control/chiCmd</property></difference>
    </function>
    <function name="daveml/F16_control/chiErr">
      <description>autopilotTrackErrorWrapped [deg]</description>
      <ifthen><gt><abs><property>daveml/F16_control/chiErrUnwrapped</property></abs><value>180.0</value></gt><ifthen><gt><property>daveml/F16_control/chiErrUnwrapped</property><value>0.0</value></gt><difference><property>daveml/F16_control/chiErrUnwrapped</property><value>360.0</value></difference><sum><property>daveml/F16_control/chiErrUnwrapped</property><value>360.0</value></sum></ifthen><property>daveml/F16_control/chiErrUnwrapped</property></ifthen>
    </function>
    <function name="daveml/F16_control/phiCmdChiErrGain">
      <description>autopilotTrackErrorFeedbackGain [deg_deg]</description>
      <value>-10.0</value>
    </function>
    <function name="daveml/F16_control/phiCmd">
      <description>autopilotCommandedBankAngle [deg]</description>
      <min><value>30.0</value><max><value>-30.0</value><product><property>daveml/F16_control/phiCmdChiErrGain</property><property>daveml/F16_control/chiErr</property></product></max></min>
    </function>
    <function name="daveml/F16_control/phiCmdSw">
      <description>switchedPhiCmd [deg]</description>
      <ifthen><gt><property>daveml/F16_control/apOn</property><value>0.5</value></gt><property>daveml/F16_control/phiCmd</property><value>0.0</value></ifthen>
    </function>
    <function name="daveml/F16_control/deltaPhi">
      <description>disturbedEulerAngle_roll [deg]</description>
      <difference><property>daveml/F16_control/phi</property><property>daveml/F16_control/phiCmdSw</property></difference>
    </function>
    <function name="daveml/F16_control/latdLQR11">
      <description>latdLQR_gain_matrix_11 [_deg]</description>
      <value>3.07804394151577</value>
    </function>
    <function name="daveml/F16_control/latdLQR12">
      <description>latdLQR_gain_matrix_12 [_deg]</description>
      <value>0.032365863044163</value>
    </function>
    <function name="daveml/F16_control/latdLQR13">
      <description>latdLQR_gain_matrix_13 [s_r]</description>
      <value>4.557858908828332</value>
    </function>
    <function name="daveml/F16_control/latdLQR14">
      <description>latdLQR_gain_matrix_14 [s_r]</description>
      <value>0.589443156647647</value>
    </function>
    <function name="daveml/F16_control/pb">
      <description>bodyAngularRate_Roll [rad_s]</description>
      <property>velocities/p-aero-rad_sec</property>
    </function>
    <function name="daveml/F16_control/rb">
      <description>bodyAngularRate_Yaw [rad_s]</description>
      <property>velocities/r-aero-rad_sec</property>
    </function>
    <function name="daveml/F16_control/latLQR">
      <description>deltaLatLQR [frac]</description>
      <product><value>-1.0</value><sum><product><property>daveml/F16_control/latdLQR11</property><property>daveml/F16_control/deltaPhi</property></product><product><property>daveml/F16_control/latdLQR12</property><property>daveml/F16_control/beta</property></product><product><property>daveml/F16_control/latdLQR13</property><property>daveml/F16_control/pb</property></product><product><property>daveml/F16_control/latdLQR14</property><property>daveml/F16_control/rb</property></product></sum></product>
    </function>
    <function name="daveml/F16_control/latLQRsw">
      <description>switchedDeltaLatLQR [frac]</description>
      <ifthen><gt><property>daveml/F16_control/fsasOn</property><value>0.5</value></gt><property>daveml/F16_control/latLQR</property><value>0.0</value></ifthen>
    </function>
    <function name="daveml/F16_control/latStk">
      <description>pilotControl_lat [frac]</description>
      <min><value>1.0</value><max><value>-1.0</value><property>daveml/F16_control/input/latStk</property></max></min>
    </function>
    <function name="daveml/F16_control/latStkSw">
      <description>switchedPilotControl_lat [frac]</description>
      <ifthen><lt><property>daveml/F16_control/apOn</property><value>0.5</value></lt><property>daveml/F16_control/latStk</property><value>0.0</value></ifthen>
    </function>
    <function name="daveml/F16_control/totLatStk">
      <description>totalLatCmd [frac]</description>
      <min><value>1.0</value><max><value>-1.0</value><sum><property>daveml/F16_control/latStkSw</property><property>daveml/F16_control/latLQRsw</property></sum></max></min>
    </function>
    <function name="daveml/F16_control/ail">
      <description>aileronDeflection [deg] (output)</description>
      <product><value>-21.5</value><property>daveml/F16_control/totLatStk</property></product>
    </function>
    <function name="daveml/F16_aero/ail">
      <description>aileronDeflection [deg]</description>
      <property>daveml/F16_control/ail</property>
    </function>
    <function name="daveml/F16_control/latdLQR21">
      <description>latdLQR_gain_matrix_21 [_deg]</description>
      <value>-0.70581745275452</value>
    </function>
    <function name="daveml/F16_control/latdLQR22">
      <description>latdLQR_gain_matrix_22 [_deg]</description>
      <value>-0.256362860634868</value>
    </function>
    <function name="daveml/F16_control/latdLQR23">
      <description>latdLQR_gain_matrix_23 [s_r]</description>
      <value>-1.073666149713151</value>
    </function>
    <function name="daveml/F16_control/latdLQR24">
      <description>latdLQR_gain_matrix_24 [s_r]</description>
      <value>0.822114635953878</value>
    </function>
    <function name="daveml/F16_control/dirLQR">
      <description>deltaDirLQR [frac]</description>
      <product><value>-1.0</value><sum><product><property>daveml/F16_control/latdLQR21</property><property>daveml/F16_control/deltaPhi</property></product><product><property>daveml/F16_control/latdLQR22</property><property>daveml/F16_control/beta</property></product><product><property>daveml/F16_control/latdLQR23</property><property>daveml/F16_control/pb</property></product><product><property>daveml/F16_control/latdLQR24</property><property>daveml/F16_control/rb</property></product></sum></product>
    </function>
    <function name="daveml/F16_control/dirLQRsw">
      <description>switchedDeltaDirLQR [frac]</description>
      <ifthen><gt><property>daveml/F16_control/fsasOn</property><value>0.5</value></gt><property>daveml/F16_control/dirLQR</property><value>0.0</value></ifthen>
    </function>
    <function name="daveml/F16_control/pedal">
      <description>pilotControl_yaw [frac]</description>
      <min><value>1.0</value><max><value>-1.0</value><property>daveml/F16_control/input/pedal</property></max></min>
    </function>
    <function name="daveml/F16_control/pedalSw">
      <description>switchedPilotControl_yaw [frac]</description>
      <ifthen><lt><property>daveml/F16_control/apOn</property><value>0.5</value></lt><property>daveml/F16_control/pedal</property><value>0.0</value></ifthen>
    </function>
    <function name="daveml/F16_control/totPedal">
      <description>totalDirCmd [frac]</description>
      <min><value>1.0</value><max><value>-1.0</value><sum><property>daveml/F16_control/pedalSw</property><property>daveml/F16_control/dirLQRsw</property></sum></max></min>
    </function>
    <function name="daveml/F16_control/rdr">
      <description>rudderDeflection [deg] (output)</description>
      <sum><product><value>-30.0</value><property>daveml/F16_control/totPedal</property></product><product><value>0.008</value><property>daveml/F16_control/ail</property></product></sum>
    </function>
    <function name="daveml/F16_aero/rdr">
      <description>rudderDeflection [deg]</description>
      <property>daveml/F16_control/rdr</property>
    </function>
    <function name="daveml/F16_aero/rtd">
      <description>rtd [deg_rad]</description>
      <quotient><value>180.0</value><value>3.14159265</value></quotient>
    </function>
    <function name="daveml/F16_aero/cbar">
      <description>referenceWingChord [ft] (output)</description>
      <value>11.32</value>
    </function>
    <function name="daveml/F16_aero/bspan">
      <description>referenceWingSpan [ft] (output)</description>
      <value>30.0</value>
    </function>
    <function name="daveml/F16_aero/sref">
      <description>referenceWingArea [ft2] (output)</description>
      <value>300.0</value>
    </function>
    <function name="daveml/F16_aero/del">
      <description>del [nd]</description>
      <quotient><property>daveml/F16_aero/el</property><value>25.0</value></quotient>
    </function>
    <function name="daveml/F16_aero/dail">
      <description>dail [nd]</description>
      <quotient><property>daveml/F16_aero/ail</property><value>20.0</value></quotient>
    </function>
    <function name="daveml/F16_aero/drdr">
      <description>drdr [nd]</description>
      <quotient><property>daveml/F16_aero/rdr</property><value>30.0</value></quotient>
    </function>
    <function name="daveml/F16_aero/cxt">
      <description>CX0 [nd]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/el</independentVar>
        <independentVar lookup="column">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -5.0 0.0 5.0 10.0 15.0 20.0 25.0 30.0 35.0 40.0 45.0
          -24.0 -0.099 -0.081 -0.081 -0.063 -0.025 0.044 0.097 0.113 0.145 0.167 0.174 0.166
          -12.0 -0.048 -0.038 -0.04 -0.021 0.016 0.083 0.127 0.137 0.162 0.177 0.179 0.167
          0.0 -0.022 -0.02 -0.021 -0.004 0.032 0.094 0.128 0.13 0.154 0.161 0.155 0.138
          12.0 -0.04 -0.038 -0.039 -0.025 0.006 0.062 0.087 0.085 0.1 0.11 0.104 0.091
          24.0 -0.083 -0.073 -0.076 -0.072 -0.046 0.012 0.024 0.025 0.043 0.053 0.047 0.04
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/cy0">
      <description>CY0 [nd]</description>
      <sum><product><value>-0.02</value><property>daveml/F16_aero/beta</property></product><product><value>0.021</value><property>daveml/F16_aero/dail</property></product><product><value>0.086</value><property>daveml/F16_aero/drdr</property></product></sum>
    </function>
    <function name="daveml/F16_aero/czt">
      <description>CZ0 [nd]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 0.77
          -5.0 0.241
          0.0 -0.1
          5.0 -0.416
          10.0 -0.731
          15.0 -1.053
          20.0 -1.366
          25.0 -1.646
          30.0 -1.917
          35.0 -2.12
          40.0 -2.248
          45.0 -2.229
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/cz1">
      <description>CZ1 [nd]</description>
      <sum><product><property>daveml/F16_aero/czt</property><sum><value>1.0</value><product><value>-1.0</value><pow><quotient><property>daveml/F16_aero/beta</property><property>daveml/F16_aero/rtd</property></quotient><value>2.0</value></pow></product></sum></product><product><value>-0.19</value><property>daveml/F16_aero/del</property></product></sum>
    </function>
    <function name="daveml/F16_aero/tvt">
      <description>tvt [ft_s]</description>
      <product><value>2.0</value><property>daveml/F16_aero/vt</property></product>
    </function>
    <function name="daveml/F16_aero/b2v">
      <description>b2v [nd]</description>
      <quotient><property>daveml/F16_aero/bspan</property><property>daveml/F16_aero/tvt</property></quotient>
    </function>
    <function name="daveml/F16_aero/cq2v">
      <description>cq2v [nd]</description>
      <product><property>daveml/F16_aero/cbar</property><quotient><property>daveml/F16_aero/q</property><property>daveml/F16_aero/tvt</property></quotient></product>
    </function>
    <function name="daveml/F16_aero/absbeta">
      <description>absbeta [deg]</description>
      <abs><property>daveml/F16_aero/beta</property></abs>
    </function>
    <function name="daveml/F16_aero/absCl0">
      <description>absCl0 [nd]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/absbeta</independentVar>
        <independentVar lookup="column">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -5.0 0.0 5.0 10.0 15.0 20.0 25.0 30.0 35.0 40.0 45.0
          0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0
          5.0 -0.001 -0.004 -0.008 -0.012 -0.016 -0.022 -0.022 -0.021 -0.015 -0.008 -0.013 -0.015
          10.0 -0.003 -0.009 -0.017 -0.024 -0.03 -0.041 -0.045 -0.04 -0.016 -0.002 -0.01 -0.019
          15.0 -0.001 -0.01 -0.02 -0.03 -0.039 -0.054 -0.057 -0.054 -0.023 -0.006 -0.014 -0.027
          20.0 0.0 -0.01 -0.022 -0.034 -0.047 -0.06 -0.069 -0.067 -0.033 -0.036 -0.035 -0.035
          25.0 0.007 -0.01 -0.023 -0.034 -0.049 -0.063 -0.081 -0.079 -0.06 -0.058 -0.062 -0.059
          30.0 0.009 -0.011 -0.023 -0.037 -0.05 -0.068 -0.089 -0.088 -0.091 -0.076 -0.077 -0.076
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/absCn0">
      <description>absCn0 [nd]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/absbeta</independentVar>
        <independentVar lookup="column">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -5.0 0.0 5.0 10.0 15.0 20.0 25.0 30.0 35.0 40.0 45.0
          0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0
          5.0 0.018 0.019 0.018 0.019 0.019 0.018 0.013 0.007 0.004 -0.014 -0.017 -0.033
          10.0 0.038 0.042 0.042 0.042 0.043 0.039 0.03 0.017 0.004 -0.035 -0.047 -0.057
          15.0 0.056 0.057 0.059 0.058 0.058 0.053 0.032 0.012 0.002 -0.046 -0.071 -0.073
          20.0 0.064 0.077 0.076 0.074 0.073 0.057 0.029 0.007 0.012 -0.034 -0.065 -0.041
          25.0 0.074 0.086 0.093 0.089 0.08 0.062 0.049 0.022 0.028 -0.012 -0.002 -0.013
          30.0 0.079 0.09 0.106 0.106 0.096 0.08 0.068 0.03 0.064 0.015 0.011 -0.001
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/clt">
      <description>Cl0 [nd]</description>
      <ifthen><lt><property>daveml/F16_aero/beta</property><value>0.0</value></lt><product><value>-1.0</value><property>daveml/F16_aero/absCl0</property></product><property>daveml/F16_aero/absCl0</property></ifthen>
    </function>
    <function name="daveml/F16_aero/cmt">
      <description>Cm0 [nd]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/el</independentVar>
        <independentVar lookup="column">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -5.0 0.0 5.0 10.0 15.0 20.0 25.0 30.0 35.0 40.0 45.0
          -24.0 0.205 0.168 0.186 0.196 0.213 0.251 0.245 0.238 0.252 0.231 0.198 0.192
          -12.0 0.081 0.077 0.107 0.11 0.11 0.141 0.127 0.119 0.133 0.108 0.081 0.093
          0.0 -0.046 -0.02 -0.009 -0.005 -0.006 0.01 0.006 -0.001 0.014 0.0 -0.013 0.032
          12.0 -0.174 -0.145 -0.121 -0.127 -0.129 -0.102 -0.097 -0.113 -0.087 -0.084 -0.069 -0.006
          24.0 -0.259 -0.202 -0.184 -0.193 -0.199 -0.15 -0.16 -0.167 -0.104 -0.076 -0.041 -0.005
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/cnt">
      <description>Cn0 [nd]</description>
      <ifthen><lt><property>daveml/F16_aero/beta</property><value>0.0</value></lt><product><value>-1.0</value><property>daveml/F16_aero/absCn0</property></product><property>daveml/F16_aero/absCn0</property></ifthen>
    </function>
    <function name="daveml/F16_aero/cxq">
      <description>CXq [_rad]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -0.267
          -5.0 -0.11
          0.0 0.308
          5.0 1.34
          10.0 2.08
          15.0 2.91
          20.0 2.76
          25.0 2.05
          30.0 1.5
          35.0 1.49
          40.0 1.83
          45.0 1.21
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/cyr">
      <description>CYr [_rad]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 0.882
          -5.0 0.852
          0.0 0.876
          5.0 0.958
          10.0 0.962
          15.0 0.974
          20.0 0.819
          25.0 0.483
          30.0 0.59
          35.0 1.21
          40.0 -0.493
          45.0 -1.04
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/cyp">
      <description>CYp [_rad]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -0.108
          -5.0 -0.108
          0.0 -0.188
          5.0 0.11
          10.0 0.258
          15.0 0.226
          20.0 0.344
          25.0 0.362
          30.0 0.611
          35.0 0.529
          40.0 0.298
          45.0 -0.227
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/czq">
      <description>CZq [_rad]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -8.8
          -5.0 -25.8
          0.0 -28.9
          5.0 -31.4
          10.0 -31.2
          15.0 -30.7
          20.0 -27.7
          25.0 -28.2
          30.0 -29.0
          35.0 -29.8
          40.0 -38.3
          45.0 -35.3
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/clr">
      <description>Clr [_rad]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -0.126
          -5.0 -0.026
          0.0 0.063
          5.0 0.113
          10.0 0.208
          15.0 0.23
          20.0 0.319
          25.0 0.437
          30.0 0.68
          35.0 0.1
          40.0 0.447
          45.0 -0.33
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/clp">
      <description>Clp [s_rad]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -0.36
          -5.0 -0.359
          0.0 -0.443
          5.0 -0.42
          10.0 -0.383
          15.0 -0.375
          20.0 -0.329
          25.0 -0.294
          30.0 -0.23
          35.0 -0.21
          40.0 -0.12
          45.0 -0.1
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/cmq">
      <description>Cmq [s_rad]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -7.21
          -5.0 -5.4
          0.0 -5.23
          5.0 -5.26
          10.0 -6.11
          15.0 -6.64
          20.0 -5.69
          25.0 -6.0
          30.0 -6.2
          35.0 -6.4
          40.0 -6.6
          45.0 -6.0
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/cnr">
      <description>Cnr [s_rad]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -0.38
          -5.0 -0.363
          0.0 -0.378
          5.0 -0.386
          10.0 -0.37
          15.0 -0.453
          20.0 -0.55
          25.0 -0.582
          30.0 -0.595
          35.0 -0.637
          40.0 -1.02
          45.0 -0.84
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/cnp">
      <description>Cnp [s_rad]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 0.061
          -5.0 0.052
          0.0 0.052
          5.0 -0.012
          10.0 -0.013
          15.0 -0.024
          20.0 0.05
          25.0 0.15
          30.0 0.13
          35.0 0.158
          40.0 0.24
          45.0 0.15
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/dclda">
      <description>ClDA [_deg]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/beta</independentVar>
        <independentVar lookup="column">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -5.0 0.0 5.0 10.0 15.0 20.0 25.0 30.0 35.0 40.0 45.0
          -30.0 -0.041 -0.052 -0.053 -0.056 -0.05 -0.056 -0.082 -0.059 -0.042 -0.038 -0.027 -0.017
          -20.0 -0.041 -0.053 -0.053 -0.053 -0.05 -0.051 -0.066 -0.043 -0.038 -0.027 -0.023 -0.016
          -10.0 -0.042 -0.053 -0.052 -0.051 -0.049 -0.049 -0.043 -0.035 -0.026 -0.016 -0.018 -0.014
          0.0 -0.04 -0.052 -0.051 -0.052 -0.048 -0.048 -0.042 -0.037 -0.031 -0.026 -0.017 -0.012
          10.0 -0.043 -0.049 -0.048 -0.049 -0.043 -0.042 -0.042 -0.036 -0.025 -0.021 -0.016 -0.011
          20.0 -0.044 -0.048 -0.048 -0.047 -0.042 -0.041 -0.02 -0.028 -0.013 -0.014 -0.011 -0.01
          30.0 -0.043 -0.049 -0.047 -0.045 -0.042 -0.037 -0.003 -0.013 -0.01 -0.003 -0.007 -0.008
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/dcldr">
      <description>ClDR [_deg]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/beta</independentVar>
        <independentVar lookup="column">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -5.0 0.0 5.0 10.0 15.0 20.0 25.0 30.0 35.0 40.0 45.0
          -30.0 0.005 0.017 0.014 0.01 -0.005 0.009 0.019 0.005 0.0 -0.005 -0.011 0.008
          -20.0 0.007 0.016 0.014 0.014 0.013 0.009 0.012 0.005 0.0 0.004 0.009 0.007
          -10.0 0.013 0.013 0.011 0.012 0.011 0.009 0.008 0.005 0.0 0.005 0.003 0.005
          0.0 0.018 0.015 0.015 0.014 0.014 0.014 0.014 0.015 0.013 0.011 0.006 0.001
          10.0 0.015 0.014 0.013 0.013 0.012 0.011 0.011 0.01 0.008 0.008 0.007 0.003
          20.0 0.021 0.011 0.01 0.011 0.01 0.009 0.008 0.01 0.006 0.005 0.0 0.001
          30.0 0.023 0.01 0.011 0.011 0.011 0.01 0.008 0.01 0.006 0.014 0.02 0.0
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/dcnda">
      <description>CnDA [_deg]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/beta</independentVar>
        <independentVar lookup="column">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -5.0 0.0 5.0 10.0 15.0 20.0 25.0 30.0 35.0 40.0 45.0
          -30.0 0.001 -0.027 -0.017 -0.013 -0.012 -0.016 0.001 0.017 0.011 0.017 0.008 0.016
          -20.0 0.002 -0.014 -0.016 -0.016 -0.014 -0.019 -0.021 0.002 0.012 0.016 0.015 0.011
          -10.0 -0.006 -0.008 -0.006 -0.006 -0.005 -0.008 -0.005 0.007 0.004 0.007 0.006 0.006
          0.0 -0.011 -0.011 -0.01 -0.009 -0.008 -0.006 0.0 0.004 0.007 0.01 0.004 0.01
          10.0 -0.015 -0.015 -0.014 -0.012 -0.011 -0.008 -0.002 0.002 0.006 0.012 0.011 0.011
          20.0 -0.024 -0.01 -0.004 -0.002 -0.001 0.003 0.014 0.006 -0.001 0.004 0.004 0.006
          30.0 -0.022 0.002 -0.003 -0.005 -0.003 -0.001 -0.009 -0.009 -0.001 0.003 -0.002 0.001
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/dcndr">
      <description>CnDR [_deg]</description>
      <table>
        <independentVar lookup="row">daveml/F16_aero/beta</independentVar>
        <independentVar lookup="column">daveml/F16_aero/alpha</independentVar>
        <tableData>
          -10.0 -5.0 0.0 5.0 10.0 15.0 20.0 25.0 30.0 35.0 40.0 45.0
          -30.0 -0.018 -0.052 -0.052 -0.052 -0.054 -0.049 -0.059 -0.051 -0.03 -0.037 -0.026 -0.013
          -20.0 -0.028 -0.051 -0.043 -0.046 -0.045 -0.049 -0.057 -0.052 -0.03 -0.033 -0.03 -0.008
          -10.0 -0.037 -0.041 -0.038 -0.04 -0.04 -0.038 -0.037 -0.03 -0.027 -0.024 -0.019 -0.013
          0.0 -0.048 -0.045 -0.045 -0.045 -0.044 -0.045 -0.047 -0.048 -0.049 -0.045 -0.033 -0.016
          10.0 -0.043 -0.044 -0.041 -0.041 -0.04 -0.038 -0.034 -0.035 -0.035 -0.029 -0.022 -0.009
          20.0 -0.052 -0.034 -0.036 -0.036 -0.035 -0.028 -0.024 -0.023 -0.02 -0.016 -0.01 -0.014
          30.0 -0.062 -0.034 -0.027 -0.028 -0.027 -0.027 -0.023 -0.023 -0.019 -0.009 -0.025 -0.01
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_aero/cl1">
      <description>Cl1 [nd]</description>
      <sum><property>daveml/F16_aero/clt</property><product><property>daveml/F16_aero/dclda</property><property>daveml/F16_aero/dail</property></product><product><property>daveml/F16_aero/dcldr</property><property>daveml/F16_aero/drdr</property></product></sum>
    </function>
    <function name="daveml/F16_aero/cn1">
      <description>Cn [nd]</description>
      <sum><property>daveml/F16_aero/cnt</property><product><property>daveml/F16_aero/dcnda</property><property>daveml/F16_aero/dail</property></product><product><property>daveml/F16_aero/dcndr</property><property>daveml/F16_aero/drdr</property></product></sum>
    </function>
    <function name="daveml/F16_aero/cx">
      <description>aeroBodyForceCoefficient_X [nd] (output)</description>
      <sum><property>daveml/F16_aero/cxt</property><product><property>daveml/F16_aero/cq2v</property><property>daveml/F16_aero/cxq</property></product></sum>
    </function>
    <function name="daveml/F16_aero/cy">
      <description>aeroBodyForceCoefficient_Y [nd] (output)</description>
      <sum><property>daveml/F16_aero/cy0</property><product><property>daveml/F16_aero/b2v</property><sum><product><property>daveml/F16_aero/cyp</property><property>daveml/F16_aero/p</property></product><product><property>daveml/F16_aero/cyr</property><property>daveml/F16_aero/r</property></product></sum></product></sum>
    </function>
    <function name="daveml/F16_aero/cz">
      <description>aeroBodyForceCoefficient_Z [nd] (output)</description>
      <sum><property>daveml/F16_aero/cz1</property><product><property>daveml/F16_aero/cq2v</property><property>daveml/F16_aero/czq</property></product></sum>
    </function>
    <function name="daveml/F16_aero/cl">
      <description>aeroBodyMomentCoefficient_Roll [nd] (output)</description>
      <sum><property>daveml/F16_aero/cl1</property><product><property>daveml/F16_aero/b2v</property><sum><product><property>daveml/F16_aero/clp</property><property>daveml/F16_aero/p</property></product><product><property>daveml/F16_aero/clr</property><property>daveml/F16_aero/r</property></product></sum></product></sum>
    </function>
    <function name="daveml/F16_aero/cm">
      <description>aeroBodyMomentCoefficient_Pitch [nd] (output)</description>
      <sum><property>daveml/F16_aero/cmt</property><product><property>daveml/F16_aero/cq2v</property><property>daveml/F16_aero/cmq</property></product></sum>
    </function>
    <function name="daveml/F16_aero/cn">
      <description>aeroBodyMomentCoefficient_Yaw [nd] (output)</description>
      <sum><property>daveml/F16_aero/cn1</property><product><property>daveml/F16_aero/b2v</property><sum><product><property>daveml/F16_aero/cnp</property><property>daveml/F16_aero/p</property></product><product><property>daveml/F16_aero/cnr</property><property>daveml/F16_aero/r</property></product></sum></product></sum>
    </function>
    <function name="daveml/F16_control/longLQR21">
      <description>longLQR_gain_matrix_21 [h_nmi]</description>
      <value>0.997260602961658</value>
    </function>
    <function name="daveml/F16_control/longLQR22">
      <description>longLQR_gain_matrix_22 [_deg]</description>
      <value>-0.025467711176391</value>
    </function>
    <function name="daveml/F16_control/longLQR23">
      <description>longLQR_gain_matrix_23 [s_r]</description>
      <value>1.213308488207827</value>
    </function>
    <function name="daveml/F16_control/longLQR24">
      <description>longLQR_gain_matrix_24 [_deg]</description>
      <value>0.208744369535208</value>
    </function>
    <function name="daveml/F16_control/throttleLQR">
      <description>deltaThrottleLQR [frac]</description>
      <product><value>-1.0</value><sum><product><property>daveml/F16_control/longLQR21</property><property>daveml/F16_control/deltaVequiv</property></product><product><property>daveml/F16_control/longLQR22</property><property>daveml/F16_control/deltaAlpha</property></product><product><property>daveml/F16_control/longLQR23</property><property>daveml/F16_control/qb</property></product><product><property>daveml/F16_control/longLQR24</property><property>daveml/F16_control/deltaTheta</property></product></sum></product>
    </function>
    <function name="daveml/F16_control/throttleLQRsw">
      <description>switchedDeltaThrottleLQR [frac]</description>
      <ifthen><gt><property>daveml/F16_control/fsasOn</property><value>0.5</value></gt><property>daveml/F16_control/throttleLQR</property><value>0.0</value></ifthen>
    </function>
    <function name="daveml/F16_control/throttle">
      <description>pilotControl_throttle [frac]</description>
      <min><value>1.0</value><max><value>0.0</value><property>daveml/F16_control/input/throttle</property></max></min>
    </function>
    <function name="daveml/F16_control/throttleSw">
      <description>switchedPilotControl_throttle [frac]</description>
      <ifthen><lt><property>daveml/F16_control/apOn</property><value>0.5</value></lt><property>daveml/F16_control/throttle</property><value>0.0</value></ifthen>
    </function>
    <function name="daveml/F16_control/throttleTrim">
      <description>trimmedPilotControl_throttle [frac]</description>
      <property>daveml/F16_control/input/throttleTrim</property>
    </function>
    <function name="daveml/F16_control/totThrottle">
      <description>totalThrottle [frac]</description>
      <min><value>1.0</value><max><value>0.0</value><sum><property>daveml/F16_control/throttleTrim</property><property>daveml/F16_control/throttleSw</property><property>daveml/F16_control/throttleLQRsw</property></sum></max></min>
    </function>
    <function name="daveml/F16_control/PWR">
      <description>powerLeverAngle [pct] (output)</description>
      <product><value>100.0</value><property>daveml/F16_control/totThrottle</property></product>
    </function>
    <function name="daveml/F16_prop/PWR">
      <description>powerLeverAngle [pct]</description>
      <property>daveml/F16_control/PWR</property>
    </function>
    <function name="daveml/F16_prop/ALT">
      <description>altitudeMSL [ft]</description>
      <property>position/geod-alt-ft</property>
    </function>
    <function name="daveml/F16_prop/RMACH">
      <description>mach [nd]</description>
      <property>velocities/mach</property>
    </function>
    <function name="daveml/F16_prop/MIL_PWR">
      <description>milPwr [nd]</description>
      <value>50.0</value>
    </function>
    <function name="daveml/F16_prop/T_IDLE">
      <description>idleThrust [lb]</description>
      <table>
        <independentVar lookup="row">daveml/F16_prop/RMACH</independentVar>
        <independentVar lookup="column">daveml/F16_prop/ALT</independentVar>
        <tableData>
          0.0 10000.0 20000.0 30000.0 40000.0 50000.0
          0.0 1060.0 670.0 880.0 1140.0 1500.0 1860.0
          0.2 635.0 425.0 690.0 1010.0 1330.0 1700.0
          0.4 60.0 25.0 345.0 755.0 1130.0 1525.0
          0.6 -1020.0 -710.0 -300.0 350.0 910.0 1360.0
          0.8 -2700.0 -1900.0 -1300.0 -247.0 600.0 1100.0
          1.0 -3600.0 -1400.0 -595.0 -342.0 -200.0 700.0
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_prop/T_MIL">
      <description>militaryThrust [lb]</description>
      <table>
        <independentVar lookup="row">daveml/F16_prop/RMACH</independentVar>
        <independentVar lookup="column">daveml/F16_prop/ALT</independentVar>
        <tableData>
          0.0 10000.0 20000.0 30000.0 40000.0 50000.0
          0.0 12680.0 9150.0 6200.0 3950.0 2450.0 1400.0
          0.2 12680.0 9150.0 6313.0 4040.0 2470.0 1400.0
          0.4 12610.0 9312.0 6610.0 4290.0 2600.0 1560.0
          0.6 12640.0 9839.0 7090.0 4660.0 2840.0 1660.0
          0.8 12390.0 10176.0 7750.0 5320.0 3250.0 1930.0
          1.0 11680.0 9848.0 8050.0 6100.0 3800.0 2310.0
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_prop/T_MAX">
      <description>maxThrust [lb]</description>
      <table>
        <independentVar lookup="row">daveml/F16_prop/RMACH</independentVar>
        <independentVar lookup="column">daveml/F16_prop/ALT</independentVar>
        <tableData>
          0.0 10000.0 20000.0 30000.0 40000.0 50000.0
          0.0 20000.0 15000.0 10800.0 7000.0 4000.0 2500.0
          0.2 21420.0 15700.0 11225.0 7323.0 4435.0 2600.0
          0.4 22700.0 16860.0 12250.0 8154.0 5000.0 2835.0
          0.6 24240.0 18910.0 13760.0 9285.0 5700.0 3215.3
          0.8 28070.0 21075.0 15975.0 11115.0 6860.0 3950.0
          1.0 28885.0 23319.0 18300.0 13484.0 8642.0 5057.0
        </tableData>
      </table>
    </function>
    <function name="daveml/F16_prop/FEX">
      <description>thrustBodyForce_X [lbf] (output)</description>
      <ifthen><lt><property>daveml/F16_prop/PWR</property><property>daveml/F16_prop/MIL_PWR</property></lt><sum><property>daveml/F16_prop/T_IDLE</property><quotient><product><property>daveml/F16_prop/PWR</property><difference><property>daveml/F16_prop/T_MIL</property><property>daveml/F16_prop/T_IDLE</property></difference></product><property>daveml/F16_prop/MIL_PWR</property></quotient></sum><sum><property>daveml/F16_prop/T_MIL</property><quotient><product><difference><property>daveml/F16_prop/PWR</property><property>daveml/F16_prop/MIL_PWR</property></difference><difference><property>daveml/F16_prop/T_MAX</property><property>daveml/F16_prop/T_MIL</property></difference></product><difference><value>100.0</value><property>daveml/F16_prop/MIL_PWR</property></difference></quotient></sum></ifthen>
    </function>
    <function name="daveml/F16_prop/FEY">
      <description>thrustBodyForce_Y [lbf] (output)</description>
      <value>0.0</value>
    </function>
    <function name="daveml/F16_prop/FEZ">
      <description>thrustBodyForce_Z [lbf] (output)</description>
      <value>0.0</value>
    </function>
    <function name="daveml/F16_prop/TEL">
      <description>thrustBodyMoment_Roll [ftlbf] (output)</description>
      <value>0.0</value>
    </function>
    <function name="daveml/F16_prop/TEM">
      <description>thrustBodyMoment_Pitch [ftlbf] (output)</description>
      <value>0.0</value>
    </function>
    <function name="daveml/F16_prop/TEN">
      <description>thrustBodyMoment_Yaw [ftlbf] (output)</description>
      <value>0.0</value>
    </function>
    <function name="daveml/F16_inertia/CG_PCT_MAC">
      <description>vrsPositionOfCM [pct]</description>
      <value>25.0</value>
    </function>
    <function name="daveml/F16_inertia/CBAR">
      <description>referenceWingChord [ft]</description>
      <value>11.32</value>
    </function>
    <function name="daveml/F16_inertia/XIXX">
      <description>bodyMomentOfInertia_Roll [slugft2] (output)</description>
      <value>9496.0</value>
    </function>
    <function name="daveml/F16_inertia/XIYY">
      <description>bodyMomentOfInertia_Pitch [slugft2] (output)</description>
      <value>55814.0</value>
    </function>
    <function name="daveml/F16_inertia/XIZZ">
      <description>bodyMomentOfInertia_Yaw [slugft2] (output)</description>
      <value>63100.0</value>
    </function>
    <function name="daveml/F16_inertia/XIZX">
      <description>bodyProductOfInertia_ZX [slugft2] (output)</description>
      <value>982.0</value>
    </function>
    <function name="daveml/F16_inertia/XIXY">
      <description>bodyProductOfInertia_XY [slugft2] (output)</description>
      <value>0.0</value>
    </function>
    <function name="daveml/F16_inertia/XIYZ">
      <description>bodyProductOfInertia_YZ [slugft2] (output)</description>
      <value>0.0</value>
    </function>
    <function name="daveml/F16_inertia/XMASS">
      <description>totalMass [slug] (output)</description>
      <value>637.1595</value>
    </function>
    <function name="daveml/F16_inertia/DYCG">
      <description>bodyPositionOfCmWrtMrc_Y [ft] (output)</description>
      <value>0.0</value>
    </function>
    <function name="daveml/F16_inertia/DZCG">
      <description>bodyPositionOfCmWrtMrc_Z [ft] (output)</description>
      <value>0.0</value>
    </function>
    <function name="daveml/F16_inertia/DXCG">
      <description>bodyPositionOfCmWrtMrc_X [ft] (output)</description>
      <product><value>0.01</value><property>daveml/F16_inertia/CBAR</property><difference><value>35.0</value><property>daveml/F16_inertia/CG_PCT_MAC</property></difference></product>
    </function>
    <axis name="X" frame="BODY">
      <function name="aero/x-daveml">
        <product><property>aero/qbar-area</property><property>daveml/F16_aero/cx</property></product>
      </function>
    </axis>
    <axis name="Y" frame="BODY">
      <function name="aero/y-daveml">
        <product><property>aero/qbar-area</property><property>daveml/F16_aero/cy</property></product>
      </function>
    </axis>
    <axis name="Z" frame="BODY">
      <function name="aero/z-daveml">
        <product><property>aero/qbar-area</property><property>daveml/F16_aero/cz</property></product>
      </function>
    </axis>
    <axis name="ROLL" frame="BODY">
      <function name="aero/roll-daveml">
        <product><property>aero/qbar-area</property><property>metrics/bw-ft</property><property>daveml/F16_aero/cl</property></product>
      </function>
    </axis>
    <axis name="PITCH" frame="BODY">
      <function name="aero/pitch-daveml">
        <product><property>aero/qbar-area</property><property>metrics/cbarw-ft</property><property>daveml/F16_aero/cm</property></product>
      </function>
    </axis>
    <axis name="YAW" frame="BODY">
      <function name="aero/yaw-daveml">
        <product><property>aero/qbar-area</property><property>metrics/bw-ft</property><property>daveml/F16_aero/cn</property></product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
