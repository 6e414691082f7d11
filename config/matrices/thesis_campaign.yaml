# The thesis's squeal campaign (section 5.2.2, Figs. 5.5-5.7), run as in Fig. 5.1: for each pressure level,
# start at the highest speed and decrease step by step; after each application read the disc temperature and
# cool down below the limit before the next one.  Pressure levels cover the squeal-prone range 3.3-4.3 bar
# (23 of 30 events between 3.8 and 4.3 bar) with one level either side; speeds cover the 40-90 rpm in which
# squeal was observed (more than half of the events at 40-50 rpm).  The thesis gives no hold time; 10 s
# at constant pressure is long enough for several STFT frames of a tone's onset, life and end.
name: thesis_campaign
description: Squeal campaign of the thesis, 7 pressure levels x 9 speeds, speed decreasing for each pressure
defaults:
  settle_tolerance_rpm: 2.0
  settle_time_s: 2.0
  settle_timeout_s: 60.0
  apply_rate_bar_per_s: 2.0
  pressure_tolerance_bar: 0.3
  hold_s: 10.0
  release_rate_bar_per_s: 5.0
  released_below_bar: 0.3
  cool_below_c: 40.0          # disc temperature stayed at 30-40 degC in the thesis's campaign
  cool_timeout_s: 900.0
grid:
  pressures_bar: [3.0, 3.3, 3.5, 3.8, 4.0, 4.3, 4.6]
  speeds_rpm: [90, 85, 80, 70, 60, 50, 45, 40, 35]
