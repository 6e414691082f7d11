"""Comparison: predicted unstable modes matched one to one to measured tones, and the gap metrics of the match."""
