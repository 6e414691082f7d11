"""Squeal detector: STFT peaks, SPL and dB(A), squeal events."""
