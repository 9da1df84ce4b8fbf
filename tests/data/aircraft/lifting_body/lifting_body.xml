<?xml version="1.0"?>
<?xml-stylesheet type="text/xsl" href="JSBSim.xsl"?>
<!--
  Test fixture for tests/test_vehicle_against_jsbsim.py (harness project, not a real
  vehicle): a lifting body exercising what harness.vehicle reads, each part
  held against the jsbsim wheel itself.
    - units: M2, M, IN, DEG, FT2, FT, KG, SLUG, N, LBS, SLUG*FT2, KG*M2;
    - products of inertia (JSBSim's default sign convention, and
      negated_crossproduct_inertia="false" on one point mass);
    - five point masses: explicit inertia, tube, cylinder, sphere, ball;
    - the aero reference point off the CG in x, y and z;
    - tables: 1-D CD0(mach), 2-D CL(alpha, mach), 3-D dCL(alpha, mach, flap),
      a named table, lookups clamped at the ends;
    - every supported operator (aero/op/...), declared properties, metrics
      and inertia properties read by functions, derived aero properties;
    - a DRAG force applied at the CG (apply_at_cg);
    - external reactions: a BODY thrust from fcs/thrust-lbs, a WIND drogue,
      a BODY moment.
-->
<fdm_config name="lifting_body" version="2.0" release="ALPHA"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:noNamespaceSchemaLocation="http://jsbsim.sourceforge.net/JSBSim.xsd">
  <fileheader>
    <author>harness project</author>
    <description>Lifting body test fixture</description>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 16.2 </wingarea>
    <wingspan unit="M"> 10.9 </wingspan>
    <chord unit="IN"> 58.8 </chord>
    <wing_incidence unit="DEG"> 1.5 </wing_incidence>
    <htailarea unit="FT2"> 30.0 </htailarea>
    <htailarm unit="FT"> 15.0 </htailarm>
    <vtailarea> 18.0 </vtailarea>
    <vtailarm unit="FT"> 16.0 </vtailarm>
    <location name="AERORP" unit="IN"> <x> 110.0 </x> <y> 1.5 </y> <z> 4.0 </z> </location>
    <location name="EYEPOINT" unit="M"> <x> 1.5 </x> <y> -0.2 </y> <z> 0.8 </z> </location>
    <location name="VRP" unit="FT"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </metrics>

  <mass_balance>
    <ixx unit="SLUG*FT2"> 1285.3 </ixx>
    <iyy unit="KG*M2"> 1824.9 </iyy>
    <izz unit="SLUG*FT2"> 2566.9 </izz>
    <ixy unit="SLUG*FT2"> 15.25 </ixy>
    <ixz unit="SLUG*FT2"> -120.5 </ixz>
    <iyz> 5.75 </iyz>
    <emptywt unit="KG"> 1210.0 </emptywt>
    <location name="CG" unit="IN"> <x> 120.0 </x> <y> 0.5 </y> <z> -3.0 </z> </location>
    <pointmass name="pilot" negated_crossproduct_inertia="false">
      <description>explicit inertia, structural products of inertia</description>
      <weight unit="LBS"> 180 </weight>
      <location name="POINTMASS" unit="IN"> <x> 60 </x> <y> -8 </y> <z> 10 </z> </location>
      <ixx unit="SLUG*FT2"> 2.0 </ixx>
      <iyy unit="SLUG*FT2"> 3.0 </iyy>
      <izz unit="SLUG*FT2"> 1.5 </izz>
      <ixy unit="SLUG*FT2"> 0.1 </ixy>
      <ixz unit="SLUG*FT2"> 0.3 </ixz>
      <iyz unit="SLUG*FT2"> -0.2 </iyz>
    </pointmass>
    <pointmass name="battery">
      <weight unit="SLUG"> 2.0 </weight>
      <location name="POINTMASS" unit="FT"> <x> 9 </x> <y> 0.5 </y> <z> -0.5 </z> </location>
      <form shape="cylinder">
        <radius unit="FT"> 0.3 </radius>
        <length unit="FT"> 1.5 </length>
      </form>
    </pointmass>
    <pointmass name="tank">
      <weight unit="N"> 900 </weight>
      <location name="POINTMASS" unit="M"> <x> 3.5 </x> <y> 0 </y> <z> 0.1 </z> </location>
      <form shape="tube">
        <radius unit="M"> 0.25 </radius>
        <length unit="IN"> 40 </length>
      </form>
    </pointmass>
    <pointmass name="ballast">
      <weight unit="KG"> 20 </weight>
      <location name="POINTMASS" unit="IN"> <x> 200 </x> <y> 0 </y> <z> -12 </z> </location>
      <form shape="sphere"> <radius unit="IN"> 4 </radius> </form>
    </pointmass>
    <pointmass name="sensor">
      <weight> 12.5 </weight>
      <location name="POINTMASS" unit="IN"> <x> 20 </x> <y> 3 </y> <z> 0 </z> </location>
      <form shape="ball"> <radius> 0.2 </radius> </form>
    </pointmass>
  </mass_balance>

  <ground_reactions/>
  <propulsion/>

  <external_reactions>
    <property value="0">fcs/thrust-lbs</property>
    <property value="0.5">fcs/trim-moment-norm</property>
    <force name="thrust" frame="BODY">
      <function>
        <description>thrust schedule: fcs/thrust-lbs with a Mach lapse</description>
        <product>
          <property>fcs/thrust-lbs</property>
          <table>
            <independentVar>velocities/mach</independentVar>
            <tableData>
              0.0  1.00
              1.0  0.92
              2.5  0.70
            </tableData>
          </table>
        </product>
      </function>
      <location unit="IN"> <x> 250 </x> <y> 0 </y> <z> -6 </z> </location>
      <direction> <x> 1 </x> <y> 0 </y> <z> 0.05 </z> </direction>
    </force>
    <force name="drogue" frame="WIND">
      <function name="aero/ext/drogue-lbs">
        <product>
          <property>aero/qbar-psf</property>
          <value> 0.8 </value>
          <min> <value> 1 </value> <max> <value> 0 </value> <property>velocities/mach</property> </max> </min>
        </product>
      </function>
      <location unit="IN"> <x> 300 </x> <y> -2 </y> <z> 5 </z> </location>
      <direction> <x> -2 </x> <y> 0.1 </y> <z> 0 </z> </direction>
    </force>
    <moment name="trim" frame="BODY">
      <function>
        <product>
          <property>fcs/trim-moment-norm</property>
          <property>aero/qbar-area</property>
          <value> 0.01 </value>
        </product>
      </function>
      <direction> <x> 0.1 </x> <y> 1 </y> <z> 0 </z> </direction>
    </moment>
  </external_reactions>

  <aerodynamics>
    <property value="10">fcs/flap-deg</property>
    <property>fcs/spoiler-norm</property>

    <function name="aero/coeff/CL">
      <description>lift coefficient, 2-D table of alpha and Mach</description>
      <table>
        <independentVar lookup="row">aero/alpha-rad</independentVar>
        <independentVar lookup="column">velocities/mach</independentVar>
        <tableData>
                  0.2     0.8     1.2     2.0
          -0.30  -1.10   -1.15   -0.95   -0.70
          -0.10  -0.35   -0.38   -0.30   -0.22
           0.00   0.10    0.11    0.08    0.05
           0.20   1.20    1.28    1.00    0.72
           0.40   1.45    1.40    1.10    0.80
        </tableData>
      </table>
    </function>
    <function name="aero/coeff/CD0">
      <table name="aero/coeff/CD0-table">
        <independentVar>velocities/mach</independentVar>
        <tableData>
          0.0  0.020
          0.8  0.022
          1.0  0.045
          1.2  0.040
          3.0  0.030
        </tableData>
      </table>
    </function>
    <function name="aero/coeff/dCL-flap">
      <description>flap increment, 3-D table of alpha, Mach and flap</description>
      <table>
        <independentVar lookup="row">aero/alpha-rad</independentVar>
        <independentVar lookup="column">velocities/mach</independentVar>
        <independentVar lookup="table">fcs/flap-deg</independentVar>
        <tableData breakPoint="0">
                 0.2   1.5
          -0.2   0.0   0.0
           0.4   0.0   0.0
        </tableData>
        <tableData breakPoint="10">
                 0.2   1.5
          -0.2   0.15  0.05
           0.4   0.25  0.08
        </tableData>
        <tableData breakPoint="30">
                 0.2   1.5
          -0.2   0.40  0.12
           0.4   0.55  0.16
        </tableData>
      </table>
    </function>

    <!-- every operator, each its own property -->
    <function name="aero/op/product"> <product> <property>aero/alpha-rad</property> <value>3.5</value> <property>velocities/mach</property> </product> </function>
    <function name="aero/op/product1"> <product> <property>aero/beta-rad</property> </product> </function>
    <function name="aero/op/sum"> <sum> <property>aero/alpha-rad</property> <value>0.1</value> <property>aero/beta-rad</property> <value>-1e-3</value> </sum> </function>
    <function name="aero/op/difference"> <difference> <value>1</value> <property>aero/alpha-rad</property> <property>velocities/mach</property> </difference> </function>
    <function name="aero/op/quotient"> <quotient> <property>aero/qbar-psf</property> <property>velocities/vt-fps</property> </quotient> </function>
    <function name="aero/op/quotient0"> <quotient> <property>aero/alpha-rad</property> <value>0</value> </quotient> </function>
    <function name="aero/op/pow"> <pow> <property>velocities/mach</property> <value>1.5</value> </pow> </function>
    <function name="aero/op/abs"> <abs> <property>aero/beta-rad</property> </abs> </function>
    <function name="aero/op/sin"> <sin> <property>aero/alpha-rad</property> </sin> </function>
    <function name="aero/op/cos"> <cos> <property>aero/alpha-rad</property> </cos> </function>
    <function name="aero/op/tan"> <tan> <property>aero/beta-rad</property> </tan> </function>
    <function name="aero/op/asin"> <asin> <quotient> <property>aero/beta-rad</property> <value>2</value> </quotient> </asin> </function>
    <function name="aero/op/acos"> <acos> <cos> <property>aero/alpha-rad</property> </cos> </acos> </function>
    <function name="aero/op/atan"> <atan> <property>velocities/p-aero-rad_sec</property> </atan> </function>
    <function name="aero/op/atan2"> <atan2> <property>velocities/q-aero-rad_sec</property> <property>velocities/r-aero-rad_sec</property> </atan2> </function>
    <function name="aero/op/min"> <min> <property>aero/alpha-rad</property> <property>aero/beta-rad</property> <value>0.05</value> </min> </function>
    <function name="aero/op/max"> <max> <property>aero/alpha-rad</property> <property>aero/beta-rad</property> <value>-0.05</value> </max> </function>
    <function name="aero/op/avg"> <avg> <property>aero/alpha-rad</property> <property>aero/beta-rad</property> <value>0.3</value> </avg> </function>
    <function name="aero/op/sqrt"> <sqrt> <property>aero/qbar-psf</property> </sqrt> </function>
    <function name="aero/op/sqrt-negative"> <sqrt> <property>-aero/qbar-psf</property> </sqrt> </function>
    <function name="aero/op/exp"> <exp> <property>aero/alpha-rad</property> </exp> </function>
    <function name="aero/op/ln"> <ln> <property>velocities/vt-fps</property> </ln> </function>
    <function name="aero/op/log10"> <log10> <property>velocities/vt-fps</property> </log10> </function>
    <function name="aero/op/log2"> <log2> <property>velocities/vt-fps</property> </log2> </function>
    <function name="aero/op/toradians"> <toradians> <property>aero/alpha-deg</property> </toradians> </function>
    <function name="aero/op/todegrees"> <todegrees> <property>aero/beta-rad</property> </todegrees> </function>
    <function name="aero/op/sign"> <sign> <property>aero/beta-rad</property> </sign> </function>
    <function name="aero/op/floor"> <floor> <product> <property>aero/alpha-rad</property> <value>10</value> </product> </floor> </function>
    <function name="aero/op/ceil"> <ceil> <product> <property>aero/alpha-rad</property> <value>10</value> </product> </ceil> </function>
    <function name="aero/op/integer"> <integer> <product> <property>aero/beta-rad</property> <value>100</value> </product> </integer> </function>
    <function name="aero/op/fraction"> <fraction> <product> <property>aero/beta-rad</property> <value>100</value> </product> </fraction> </function>
    <function name="aero/op/fmod"> <fmod> <property>velocities/vt-fps</property> <value>7.25</value> </fmod> </function>
    <function name="aero/op/lt"> <lt> <property>aero/alpha-rad</property> <value>0.1</value> </lt> </function>
    <function name="aero/op/le"> <le> <property>aero/alpha-rad</property> <value>0</value> </le> </function>
    <function name="aero/op/gt"> <gt> <property>aero/beta-rad</property> <value>0</value> </gt> </function>
    <function name="aero/op/ge"> <ge> <property>velocities/mach</property> <value>1</value> </ge> </function>
    <function name="aero/op/eq"> <eq> <property>fcs/flap-deg</property> <value>10</value> </eq> </function>
    <function name="aero/op/nq"> <nq> <property>fcs/flap-deg</property> <value>10</value> </nq> </function>
    <function name="aero/op/and"> <and> <property>aero/op/lt</property> <property>aero/op/gt</property> </and> </function>
    <function name="aero/op/or"> <or> <property>aero/op/le</property> <property>aero/op/ge</property> <property>aero/op/eq</property> </or> </function>
    <function name="aero/op/not"> <not> <property>aero/op/ge</property> </not> </function>
    <function name="aero/op/ifthen">
      <ifthen>
        <property>aero/op/ge</property>
        <property>aero/op/sin</property>
        <property>aero/op/cos</property>
      </ifthen>
    </function>
    <function name="aero/op/pi"> <product> <pi/> <property>aero/beta-rad</property> </product> </function>
    <function name="aero/op/constant"> <product> <value> 2 </value> <v>1.5e-1</v> <quotient> <value>1</value> <value>3</value> </quotient> </product> </function>
    <function name="aero/op/short-forms"> <sum> <p>aero/alpha-rad</p> <v>0.25</v> <t> <independentVar>aero/beta-rad</independentVar> <tableData>
      -1 -2
       1  2
    </tableData> </t> </sum> </function>
    <function name="aero/op/metrics">
      <sum>
        <property>metrics/Sw-sqft</property> <property>metrics/bw-ft</property> <property>metrics/cbarw-ft</property>
        <property>metrics/iw-rad</property> <property>metrics/iw-deg</property> <property>metrics/Sh-sqft</property>
        <property>metrics/lh-ft</property> <property>metrics/Sv-sqft</property> <property>metrics/lv-ft</property>
        <property>metrics/lh-norm</property> <property>metrics/lv-norm</property> <property>metrics/vbarh-norm</property>
        <property>metrics/vbarv-norm</property> <property>metrics/aero-rp-x-in</property> <property>metrics/aero-rp-z-in</property>
        <property>metrics/eyepoint-x-in</property> <property>metrics/eyepoint-z-in</property>
      </sum>
    </function>
    <function name="aero/op/inertia">
      <sum>
        <property>inertia/mass-slugs</property> <property>inertia/weight-lbs</property> <property>inertia/empty-weight-lbs</property>
        <property>inertia/cg-x-in</property> <property>inertia/cg-y-in</property> <property>inertia/cg-z-in</property>
        <product> <property>inertia/ixy-slugs_ft2</property> <value>1000</value> </product>
        <product> <property>inertia/ixz-slugs_ft2</property> <value>-100</value> </product>
        <property>inertia/iyz-slugs_ft2</property> <property>inertia/ixx-slugs_ft2</property>
      </sum>
    </function>
    <function name="aero/op/angles">
      <sum>
        <property>aero/alpha-deg</property> <property>aero/beta-deg</property>
        <product> <property>aero/mag-beta-rad</property> <value>7</value> </product>
        <property>aero/mag-beta-deg</property>
      </sum>
    </function>
    <function name="aero/op/spoiler"> <product> <property>fcs/spoiler-norm</property> <property>aero/qbar-psf</property> </product> </function>

    <axis name="DRAG">
      <function name="aero/force/drag_lbs">
        <description>qbar S (CD0 + k CL^2) + a spoiler increment</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <property>aero/coeff/CD0</property>
            <product> <value> 0.045 </value> <pow> <property>aero/coeff/CL</property> <value>2</value> </pow> </product>
            <product> <value> 0.08 </value> <property>fcs/spoiler-norm</property> </product>
          </sum>
        </product>
      </function>
      <function name="aero/force/drag_at_cg_lbs" apply_at_cg="true">
        <product> <property>aero/qbar-area</property> <value>0.002</value> <property>aero/mag-beta-rad</property> </product>
      </function>
    </axis>
    <axis name="SIDE">
      <function name="aero/force/side_lbs">
        <product> <property>aero/qbar-area</property> <value>-0.85</value> <property>aero/beta-rad</property> </product>
      </function>
    </axis>
    <axis name="LIFT">
      <function name="aero/force/lift_lbs">
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum> <property>aero/coeff/CL</property> <property>aero/coeff/dCL-flap</property> </sum>
        </product>
      </function>
      <function name="aero/force/lift_alpha_wing_lbs">
        <product> <property>aero/qbar-area</property> <value>0.01</value> <sin><property>aero/alpha-wing-rad</property></sin> </product>
      </function>
    </axis>
    <axis name="ROLL">
      <function name="aero/moment/roll_lbsft">
        <product>
          <property>aero/qbar-area</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product> <value>-0.092</value> <property>aero/beta-rad</property> </product>
            <product> <value>-0.484</value> <property>aero/bi2vel</property> <property>velocities/p-aero-rad_sec</property> </product>
            <product> <value>0.0798</value> <property>aero/bi2vel</property> <property>velocities/r-aero-rad_sec</property> </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="PITCH">
      <function name="aero/moment/pitch_lbsft">
        <product>
          <property>aero/qbar-area</property>
          <property>metrics/cbarw-ft</property>
          <sum>
            <value> 0.02 </value>
            <product> <value>-0.6</value> <property>aero/alpha-rad</property> </product>
            <product> <value>-12.4</value> <property>aero/ci2vel</property> <property>velocities/q-aero-rad_sec</property> </product>
            <table>
              <independentVar>aero/alpha-deg</independentVar>
              <tableData>
                -10  0.03
                  0  0.0
                 15 -0.05
              </tableData>
            </table>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="YAW">
      <function name="aero/moment/yaw_lbsft">
        <product>
          <property>aero/qbar-area</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product> <value>0.0587</value> <sin> <property>aero/beta-rad</property> </sin> <cos> <property>aero/alpha-rad</property> </cos> </product>
            <product> <value>-0.0937</value> <property>aero/bi2vel</property> <property>velocities/r-aero-rad_sec</property> </product>
          </sum>
        </product>
      </function>
      <function>
        <product> <property>aero/op/avg</property> <value>0.5</value> <property>aero/qbar-psf</property> </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
