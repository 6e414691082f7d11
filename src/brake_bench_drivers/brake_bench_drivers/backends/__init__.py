"""Backends of the drivers: hardware, file replay and the simulated bench, for CAN and for the DAQ."""
