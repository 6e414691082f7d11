# Campaign matrix of the gap diagnosis's signal-level validation (`brake-bench gap validate --signal-trials`):
# every application is rendered by the simulated bench plant (microphone volts) and heard by the real squeal
# detector, so the matrix is smaller than the event-level one: 4 pressures x 2 speeds x 4 repeats = 32
# applications. The plant's thermal model sets the disc temperature (the disc heats as the campaign runs).
name: gap_signal_validation
description: Gap signal-level validation, 4 pressures x 2 speeds, 4 repeats (32 applications)
repeats: 4
grid:
  pressures_bar: [2.0, 3.0, 4.0, 5.0]
  speeds_rpm: [120, 30]
