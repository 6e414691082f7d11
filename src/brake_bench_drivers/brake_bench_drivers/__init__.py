"""Bench drivers: CAN (pressure, speed, temperature) and DAQ (audio, vibration), hardware, replay and sim backends."""
