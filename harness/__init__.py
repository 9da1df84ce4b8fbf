"""harness: cross-validation of the NASA Armstrong oblate-Earth equations of
motion (NASA/TP-2016-218956) against JSBSim on identical vehicles and cases."""

__version__ = "0.1.0"
