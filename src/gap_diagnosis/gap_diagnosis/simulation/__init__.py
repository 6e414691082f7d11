"""Simulation: the event-level campaign simulator that validates the diagnosis with a known, withheld truth."""
