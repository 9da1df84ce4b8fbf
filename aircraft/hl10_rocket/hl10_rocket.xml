<?xml version="1.0"?>
<!--
  hl10_rocket: a rocket-powered lifting body for the harness's high-speed,
  high-altitude open-loop case (cases/hl10_boost.toml).  NOT a NESC vehicle.

  The numbers are REPRESENTATIVE, made up for this test case: this is not a
  model of the NASA/Northrop HL-10, the X-24 or the X-15, and no number below
  is taken from their flight or wind-tunnel data.  Only the orders of
  magnitude follow those research aircraft (public descriptions, e.g. the
  NASA Dryden/Armstrong HL-10 and X-15 fact sheets):
    - planform reference area 160 ft^2 (14.9 m^2, the HL-10 class), span
      13.6 ft (4.15 m), reference length 21.2 ft (6.46 m, the body length:
      lifting bodies take the length as the reference chord);
    - mass 13,500 lb (6,123 kg), constant: between the HL-10's ~10,000 lb
      launch weight and the X-15's; no propellant is modelled, so the mass,
      CG and inertia do not change during the burn;
    - inertia of a 21 ft, 420 slug body: Ixx 1,900, Iyy 12,500, Izz 13,600,
      ixz 450 slug ft^2 in JSBSim's convention (the tensor's xz element is
      +450, docs/jsbsim.md; the principal x axis is 2 deg off the body x
      axis): roll and yaw couple;
    - CG 3 in ahead of and 1 in below the aero reference point, so the
      moment transfer r x F matters: it shifts Cm by about -0.012 per unit
      normal-force coefficient, about 1.3 deg of trim alpha at Mach 3;
    - one rocket engine (XLR-11 / XLR-99 class; the case sets 20,000 lbf):
      an external BODY force along +x body at the nozzle, 110 in aft of the
      CG and 2 in above it (a small nose-down moment, a trim change at
      burnout), its magnitude the property fcs/thrust-lbs set by the case;
      no propulsion system.
  Aerodynamics (body-axis moments about the aero reference point, wind-axis
  forces), plausible for a lifting body from Mach 0.3 to 6:
    - CL(alpha, Mach), CD(alpha, Mach), Cm(alpha, Mach): 2-D tables.  CL is
      CL_alpha(M) sin(a) cos(a) + K_N(M) sin(a)|sin(a)| + 0.03 (a linear part
      falling from 2.4/rad transonic to 0.95/rad at Mach 6 plus a cross-flow
      term); CD = CD0(M) + k(M) (CL - 0.03)^2 with the transonic drag rise
      (CD0 0.060 subsonic, 0.128 at Mach 1.1, 0.066 at Mach 6) and subsonic
      L/D about 3.5; Cm = Cm_alpha(M) (alpha - alpha_0(M)), Cm_alpha
      -0.12/rad subsonic to -0.23/rad transonic to -0.11/rad at Mach 6
      (statically stable everywhere), alpha_0 8 deg subsonic to 12 deg
      hypersonic: with the CG transfer it trims near 9-11 deg at Mach 2-4
      with the elevator at zero.
    - Cm_q(M) (1-D table, -9 to -5, with aero/ci2vel), Cm_de(M) (1-D table,
      -0.32 to -0.11 per rad, fcs/elevator-pos-rad, trailing edge down
      positive), CL_de 0.2 per rad.
    - CY_beta -0.9; Cl_beta(alpha) (1-D table, -0.03 to -0.13 per rad),
      Cl_p -0.35 (aero/bi2vel), Cl_da(M) (1-D table, 0.08 to 0.03 per rad,
      fcs/aileron-pos-rad, right roll positive); Cn_beta(M) (1-D table,
      0.14 to 0.06 per rad, the X-15's loss of directional stability with
      Mach), Cn_r -0.8 (aero/bi2vel), Cn_da -0.01 (adverse yaw).
  Tables clamp at their ends (JSBSim's FGTable): the case keeps alpha within
  -10..30 deg and Mach within 0.3..6.

  Read by JSBSim itself and by harness.vehicle (only what its reader
  supports; tests/test_hl10.py holds the two equal).  Inputs the case
  supplies: fcs/thrust-lbs, fcs/elevator-pos-rad, fcs/aileron-pos-rad.
-->
<fdm_config name="hl10_rocket" version="2.0" release="ALPHA">
  <fileheader>
    <author>harness project (representative numbers, not a model of a real aircraft)</author>
    <description>Rocket-powered lifting body in the spirit of the HL-10 / X-24 / X-15, for the hl10_boost case</description>
  </fileheader>

  <metrics>
    <wingarea unit="FT2"> 160.0 </wingarea>
    <wingspan unit="FT"> 13.6 </wingspan>
    <chord unit="FT"> 21.2 </chord>
    <location name="AERORP" unit="IN"> <x> 143.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
    <location name="EYEPOINT" unit="IN"> <x> 60.0 </x> <y> 0.0 </y> <z> 14.0 </z> </location>
    <location name="VRP" unit="IN"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </metrics>

  <mass_balance>
    <ixx unit="SLUG*FT2"> 1900.0 </ixx>
    <iyy unit="SLUG*FT2"> 12500.0 </iyy>
    <izz unit="SLUG*FT2"> 13600.0 </izz>
    <ixy unit="SLUG*FT2"> 0.0 </ixy>
    <ixz unit="SLUG*FT2"> 450.0 </ixz>
    <iyz unit="SLUG*FT2"> 0.0 </iyz>
    <!-- in LBS: JSBSim's unit="SLUG" is not quite a slug (docs/jsbsim.md) -->
    <emptywt unit="LBS"> 13500.0 </emptywt>
    <location name="CG" unit="IN"> <x> 140.0 </x> <y> 0.0 </y> <z> -1.0 </z> </location>
  </mass_balance>

  <ground_reactions/>
  <propulsion/>

  <external_reactions>
    <property value="0">fcs/thrust-lbs</property>
    <force name="rocket_thrust" frame="BODY">
      <description>rocket thrust along +x body at the nozzle exit: the case's fcs/thrust-lbs</description>
      <function>
        <product>
          <property>fcs/thrust-lbs</property>
          <value> 1.0 </value>
        </product>
      </function>
      <location unit="IN"> <x> 250.0 </x> <y> 0.0 </y> <z> 1.0 </z> </location>
      <direction> <x> 1 </x> <y> 0 </y> <z> 0 </z> </direction>
    </force>
  </external_reactions>

  <aerodynamics>
    <!-- fcs/elevator-pos-rad is JSBSim's own (FGFCS ties it, 0 until set):
         not declared here.  fcs/aileron-pos-rad is not an FGFCS property. -->
    <property value="0">fcs/aileron-pos-rad</property>

    <function name="aero/coeff/CL">
      <description>lift coefficient, 2-D table of alpha (deg) and Mach</description>
      <table>
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <independentVar lookup="column">velocities/mach</independentVar>
        <tableData>
                     0.3     0.6     0.8     0.9     1.0     1.1     1.2     1.5     2.0     2.5     3.0     4.0     5.0     6.0
             -10 -0.3482 -0.3653 -0.3910 -0.4081 -0.4106 -0.3935 -0.3764 -0.3336 -0.2823 -0.2496 -0.2255 -0.1977 -0.1821 -0.1717
              -5 -0.1528 -0.1614 -0.1745 -0.1832 -0.1860 -0.1773 -0.1686 -0.1469 -0.1209 -0.1039 -0.0912 -0.0764 -0.0681 -0.0624
               0  0.0300  0.0300  0.0300  0.0300  0.0300  0.0300  0.0300  0.0300  0.0300  0.0300  0.0300  0.0300  0.0300  0.0300
               4  0.1750  0.1820  0.1924  0.1994  0.2019  0.1949  0.1880  0.1706  0.1497  0.1360  0.1258  0.1138  0.1071  0.1024
               8  0.3289  0.3427  0.3633  0.3771  0.3801  0.3664  0.3526  0.3181  0.2768  0.2502  0.2305  0.2076  0.1948  0.1861
              12  0.4886  0.5089  0.5395  0.5598  0.5613  0.5410  0.5206  0.4698  0.4088  0.3703  0.3419  0.3096  0.2915  0.2794
              16  0.6511  0.6776  0.7173  0.7438  0.7419  0.7154  0.6889  0.6226  0.5432  0.4940  0.4580  0.4179  0.3952  0.3805
              20  0.8132  0.8453  0.8935  0.9256  0.9183  0.8862  0.8540  0.7737  0.6773  0.6188  0.5765  0.5303  0.5040  0.4874
              25  1.0104  1.0487  1.1061  1.1444  1.1279  1.0896  1.0513  0.9555  0.8406  0.7729  0.7244  0.6733  0.6439  0.6261
              30  1.1960  1.2393  1.3043  1.3476  1.3192  1.2759  1.2326  1.1244  0.9945  0.9204  0.8679  0.8150  0.7842  0.7664
        </tableData>
      </table>
    </function>
    <function name="aero/coeff/CD">
      <description>drag coefficient, 2-D table of alpha (deg) and Mach</description>
      <table>
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <independentVar lookup="column">velocities/mach</independentVar>
        <tableData>
                     0.3     0.6     0.8     0.9     1.0     1.1     1.2     1.5     2.0     2.5     3.0     4.0     5.0     6.0
             -10  0.1144  0.1229  0.1363  0.1548  0.1975  0.2087  0.2032  0.1808  0.1565  0.1418  0.1310  0.1181  0.1095  0.1046
              -5  0.0727  0.0763  0.0826  0.0962  0.1348  0.1473  0.1444  0.1283  0.1117  0.1011  0.0930  0.0836  0.0777  0.0741
               0  0.0600  0.0620  0.0660  0.0780  0.1150  0.1280  0.1260  0.1120  0.0980  0.0890  0.0820  0.0740  0.0690  0.0660
               4  0.0680  0.0710  0.0765  0.0895  0.1276  0.1402  0.1377  0.1223  0.1066  0.0966  0.0889  0.0800  0.0743  0.0710
               8  0.0939  0.1001  0.1101  0.1262  0.1671  0.1789  0.1746  0.1552  0.1345  0.1217  0.1121  0.1008  0.0934  0.0892
              12  0.1399  0.1515  0.1690  0.1903  0.2350  0.2455  0.2385  0.2126  0.1841  0.1672  0.1550  0.1405  0.1305  0.1251
              16  0.2066  0.2256  0.2534  0.2818  0.3304  0.3394  0.3290  0.2946  0.2560  0.2343  0.2194  0.2019  0.1891  0.1827
              20  0.2931  0.3212  0.3618  0.3989  0.4504  0.4579  0.4435  0.3996  0.3494  0.3231  0.3060  0.2868  0.2712  0.2647
              25  0.4252  0.4667  0.5254  0.5748  0.6273  0.6332  0.6136  0.5574  0.4922  0.4616  0.4436  0.4258  0.4082  0.4035
              30  0.5767  0.6324  0.7101  0.7724  0.8214  0.8266  0.8022  0.7348  0.6561  0.6241  0.6086  0.5978  0.5809  0.5811
        </tableData>
      </table>
    </function>
    <function name="aero/coeff/Cm">
      <description>pitching moment coefficient about the aero reference point, 2-D table of alpha (deg) and Mach</description>
      <table>
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <independentVar lookup="column">velocities/mach</independentVar>
        <tableData>
                     0.3     0.6     0.8     0.9     1.0     1.1     1.2     1.5     2.0     2.5     3.0     4.0     5.0     6.0
             -10  0.0377  0.0377  0.0408  0.0471  0.0597  0.0701  0.0743  0.0730  0.0663  0.0623  0.0563  0.0499  0.0461  0.0422
              -5  0.0272  0.0272  0.0295  0.0340  0.0431  0.0509  0.0542  0.0538  0.0497  0.0475  0.0432  0.0386  0.0356  0.0326
               0  0.0168  0.0168  0.0182  0.0209  0.0265  0.0317  0.0341  0.0346  0.0332  0.0326  0.0301  0.0272  0.0251  0.0230
               4  0.0084  0.0084  0.0091  0.0105  0.0133  0.0163  0.0181  0.0192  0.0199  0.0208  0.0196  0.0182  0.0168  0.0154
               8  0.0000  0.0000  0.0000  0.0000  0.0000  0.0010  0.0020  0.0038  0.0066  0.0089  0.0092  0.0091  0.0084  0.0077
              12 -0.0084 -0.0084 -0.0091 -0.0105 -0.0133 -0.0144 -0.0140 -0.0115 -0.0066 -0.0030 -0.0013  0.0000  0.0000  0.0000
              16 -0.0168 -0.0168 -0.0182 -0.0209 -0.0265 -0.0298 -0.0301 -0.0269 -0.0199 -0.0148 -0.0118 -0.0091 -0.0084 -0.0077
              20 -0.0251 -0.0251 -0.0272 -0.0314 -0.0398 -0.0451 -0.0462 -0.0422 -0.0332 -0.0267 -0.0223 -0.0182 -0.0168 -0.0154
              25 -0.0356 -0.0356 -0.0386 -0.0445 -0.0564 -0.0643 -0.0662 -0.0614 -0.0497 -0.0415 -0.0353 -0.0295 -0.0272 -0.0250
              30 -0.0461 -0.0461 -0.0499 -0.0576 -0.0730 -0.0835 -0.0863 -0.0806 -0.0663 -0.0564 -0.0484 -0.0408 -0.0377 -0.0346
        </tableData>
      </table>
    </function>
    <function name="aero/coeff/Cmq">
      <description>pitch damping per unit q c/(2V)</description>
      <table>
        <independentVar>velocities/mach</independentVar>
        <tableData>
          0.3  -9.0
          0.9  -9.0
          1.2  -8.0
          2.0  -7.0
          3.0  -6.0
          4.0  -5.5
          6.0  -5.0
        </tableData>
      </table>
    </function>
    <function name="aero/coeff/Cmde">
      <description>elevator effectiveness, per rad (trailing edge down positive: nose down)</description>
      <table>
        <independentVar>velocities/mach</independentVar>
        <tableData>
          0.3  -0.32
          0.9  -0.30
          1.1  -0.27
          1.5  -0.24
          2.0  -0.21
          3.0  -0.17
          4.0  -0.14
          6.0  -0.11
        </tableData>
      </table>
    </function>
    <function name="aero/coeff/Clb">
      <description>dihedral effect, per rad, growing with alpha</description>
      <table>
        <independentVar>aero/alpha-deg</independentVar>
        <tableData>
          -10  -0.03
            0  -0.06
           10  -0.09
           20  -0.12
           30  -0.13
        </tableData>
      </table>
    </function>
    <function name="aero/coeff/Clda">
      <description>aileron (differential elevon) roll power, per rad</description>
      <table>
        <independentVar>velocities/mach</independentVar>
        <tableData>
          0.3  0.080
          1.0  0.070
          2.0  0.050
          4.0  0.035
          6.0  0.030
        </tableData>
      </table>
    </function>
    <function name="aero/coeff/Cnb">
      <description>directional stability, per rad, falling with Mach</description>
      <table>
        <independentVar>velocities/mach</independentVar>
        <tableData>
          0.3  0.14
          0.9  0.15
          1.2  0.16
          2.0  0.13
          3.0  0.10
          4.0  0.08
          6.0  0.06
        </tableData>
      </table>
    </function>

    <axis name="DRAG">
      <function name="aero/force/drag_lbs">
        <description>qbar S CD(alpha, Mach)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/coeff/CD</property>
        </product>
      </function>
    </axis>
    <axis name="SIDE">
      <function name="aero/force/side_lbs">
        <description>qbar S CY_beta beta</description>
        <product>
          <property>aero/qbar-area</property>
          <value> -0.9 </value>
          <property>aero/beta-rad</property>
        </product>
      </function>
    </axis>
    <axis name="LIFT">
      <function name="aero/force/lift_lbs">
        <description>qbar S (CL(alpha, Mach) + CL_de de)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <property>aero/coeff/CL</property>
            <product> <value> 0.2 </value> <property>fcs/elevator-pos-rad</property> </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="ROLL">
      <function name="aero/moment/roll_lbsft">
        <description>qbar S b (Cl_beta beta + Cl_p p b/(2V) + Cl_da da)</description>
        <product>
          <property>aero/qbar-area</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product> <property>aero/coeff/Clb</property> <property>aero/beta-rad</property> </product>
            <product> <value> -0.35 </value> <property>aero/bi2vel</property> <property>velocities/p-aero-rad_sec</property> </product>
            <product> <property>aero/coeff/Clda</property> <property>fcs/aileron-pos-rad</property> </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="PITCH">
      <function name="aero/moment/pitch_lbsft">
        <description>qbar S c (Cm(alpha, Mach) + Cm_q q c/(2V) + Cm_de de)</description>
        <product>
          <property>aero/qbar-area</property>
          <property>metrics/cbarw-ft</property>
          <sum>
            <property>aero/coeff/Cm</property>
            <product> <property>aero/coeff/Cmq</property> <property>aero/ci2vel</property> <property>velocities/q-aero-rad_sec</property> </product>
            <product> <property>aero/coeff/Cmde</property> <property>fcs/elevator-pos-rad</property> </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="YAW">
      <function name="aero/moment/yaw_lbsft">
        <description>qbar S b (Cn_beta beta + Cn_r r b/(2V) + Cn_da da)</description>
        <product>
          <property>aero/qbar-area</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product> <property>aero/coeff/Cnb</property> <property>aero/beta-rad</property> </product>
            <product> <value> -0.8 </value> <property>aero/bi2vel</property> <property>velocities/r-aero-rad_sec</property> </product>
            <product> <value> -0.01 </value> <property>fcs/aileron-pos-rad</property> </product>
          </sum>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
