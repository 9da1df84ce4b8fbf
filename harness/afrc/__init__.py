"""The AFRC oblate-Earth equations of motion, NASA/TP-2016-218956: a pure
kernel on floats and flat float64 arrays (no pandas, TOML, XML, Rerun or
JSBSim; tests/test_afrc.py enforces it).

state.py        the state vector layout (TP section 3)
derivc.py       DERIVC, the derivative (sections 4-11)
integrator.py   the TP's modified RK2, RK2, RK4, range limits (sections 13-14)
compiled.py     the integration loop compiled (numba), around the compiled vehicle
conversions.py  case initial conditions -> states -> reported quantities
"""
