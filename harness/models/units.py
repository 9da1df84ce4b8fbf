"""Unit conversions, each with its source.  Conversions happen at the edges
(case files in, reports out); inside the harness everything is ft, slug, s, rad."""

import math

M_PER_FT = 0.3048  # international foot, exact (1959 agreement; NESC TM Table 73 "ft = 0.3048 m exactly")
FT_PER_M = 1.0 / M_PER_FT
DEG_PER_RAD = 180.0 / math.pi
RAD_PER_DEG = math.pi / 180.0
IN_PER_FT = 12.0  # exact
FT_PER_IN = 1.0 / IN_PER_FT  # FGJSBBase::inchtoft: the double nearest 1/12
# JSBSim FGJSBBase::slugtolb: the weight (lbf) of one slug in JSBSim's standard
# gravity.  JSBSim divides every weight given in LBS by it to get slugs.
JSBSIM_LBS_PER_SLUG = 32.174049
JSBSIM_SLUG_PER_LBS = 1.0 / JSBSIM_LBS_PER_SLUG  # FGJSBBase::lbtoslug: JSBSim multiplies weights by it
M_PER_NMI = 1852.0  # international nautical mile, exact
KG_PER_LBM = 0.45359237  # avoirdupois pound, exact (1959 agreement)
G0_M_S2 = 9.80665  # standard gravity, exact (3rd CGPM, 1901): 1 lbf = KG_PER_LBM * G0_M_S2 N
N_PER_LBF = KG_PER_LBM * G0_M_S2
KG_PER_SLUG = N_PER_LBF / M_PER_FT  # 1 slug = 1 lbf s^2 / ft = 14.5939029... kg
K_PER_R = 5.0 / 9.0  # a rankine is 5/9 kelvin, exact
