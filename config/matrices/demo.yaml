# A short matrix for the demo and the end-to-end tests: four brake applications at the thesis's baseline
# speed (45 rpm) and one faster, below, in and at the edge of the squeal-prone window 3.3-4.3 bar.
# About 30 s of bench time; the simulated bench runs it faster than real time.
name: demo
description: Short demo matrix, 4 applications around the squeal window (about 30 s of bench time)
defaults:
  settle_tolerance_rpm: 3.0
  settle_time_s: 0.5
  settle_timeout_s: 30.0
  apply_rate_bar_per_s: 4.0
  pressure_tolerance_bar: 0.3
  hold_s: 4.0
  release_rate_bar_per_s: 8.0
  released_below_bar: 0.3
  cool_below_c: 60.0
  cool_timeout_s: 120.0
steps:
  - {speed_rpm: 80, pressure_bar: 2.0, label: below the squeal window}
  - {speed_rpm: 80, pressure_bar: 4.0}
  - {speed_rpm: 45, pressure_bar: 3.8, label: dominant squeal window}
  - {speed_rpm: 45, pressure_bar: 4.0, label: CEA baseline operating point}
