"""The AFRC state vector, NASA/TP-2016-218956 section 3, as one flat float64
array (so that the kernel can later be compiled or vectorised over vehicles).

  x[0]      t      time since integration started, s
  x[1:4]    p,q,r  body angular rate relative to inertial space, in body axes, rad/s
  x[4]      RU_h   R times the inertial horizontal speed U_h (specific angular
                   momentum), ft^2/s
  x[5]      psi_h  heading of the inertial horizontal velocity relative to lv
                   north, clockwise looking down, rad
  x[6]      W_h    inertial radial velocity, positive down, in the h-frame, ft/s
  x[7:11]   e0..e3 q_lv2b: body attitude relative to the geocentric lv-frame,
                   scalar first (TP eq. (60) convention)
  x[11]     dR     R - R_earth: height above the sphere of equatorial radius,
                   along the radius, ft
  x[12]     lambda geocentric latitude, rad
  x[13]     theta  longitude relative to the rotating Earth (e-frame), rad
"""

T = 0
P, Q, R = 1, 2, 3
RUH = 4
PSIH = 5
WH = 6
E0, E1, E2, E3 = 7, 8, 9, 10
DR = 11
LAT = 12
LON = 13
N_STATES = 14

RATES = slice(P, R + 1)
QUAT = slice(E0, E3 + 1)
