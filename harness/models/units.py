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
