"""Fitting: candidate effects solved over a strength grid on training runs, the held-out splits they are scored on."""
