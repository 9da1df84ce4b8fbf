"""The physical models every engine shares, one model per module, each
citing the equations it implements: units, planet presets, gravitation,
geodesy, rotations and frames, the US 1976 atmosphere, the air data a
vehicle is given, ground tracks, and the entry utilities.  They import
nothing above them (only harness.jit and each other)."""
