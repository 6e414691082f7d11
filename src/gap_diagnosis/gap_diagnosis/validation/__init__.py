"""Validation: blind trials of the diagnosis on simulated campaigns, and their report."""
