"""Offline analysis: recordings in, events.csv, runs.csv, summary.json, spectrograms, campaign views, report.

The same Detector as the live node runs over the recorded chunks in their recorded order.
"""
