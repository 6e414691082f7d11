"""Bench drivers: CAN (pressure, speed, temperature) and DAQ (audio, vibration) with hardware, replay and simulated backends."""
