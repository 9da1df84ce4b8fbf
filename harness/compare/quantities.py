"""The names of what two trajectories' differences hold: the columns of
harness.compare.differences.trajectory_differences (described there), the
quantities a case's tolerance may name.  Apart, so that a case is checked
(harness.compare.tolerances, `harness check`) without numpy's and pandas'
differencing code."""

DIFFERENCE_QUANTITIES = (
    "position_ecef_ft_X", "position_ecef_ft_Y", "position_ecef_ft_Z", "position_error_ft", "position_radial_ft",
    "position_along_ft", "position_cross_ft", "downrange_ft", "crossrange_ft", "latitude_deg", "latitude_ft",
    "longitude_deg", "longitude_ft", "altitude_ft", "velocity_ned_fps_N", "velocity_ned_fps_E", "velocity_ned_fps_D",
    "attitude_error_rad", "euler_deg_Roll", "euler_deg_Pitch", "euler_deg_Yaw", "rates_deg_s_Roll", "rates_deg_s_Pitch",
    "rates_deg_s_Yaw", "gravity_ecef_ftps2_X", "gravity_ecef_ftps2_Y", "gravity_ecef_ftps2_Z", "gravity_magnitude_ftps2",
    "density_slug_ft3", "mach", "dynamic_pressure_psf",
)
