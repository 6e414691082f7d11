# The thesis's 0-5 bar run at constant speed (section 5.2.2, Fig. 5.4): 338 rpm, 50 s; the pressure profile
# follows the figure's sections: 0.3 bar free rotation, 2 -> 3 -> 4 -> 4.3 -> 4.7 -> 5.0 bar up, back down
# 5.0 -> 4.3 -> 3.0 bar, then drained.  Squeal near 3400 Hz is expected at 3-4 bar on the way up and down.
name: ramp_0_5_bar
description: Fig. 5.4 pressure ramp 0-5 bar at 338 rpm over 50 s
defaults:
  settle_time_s: 2.0
  settle_timeout_s: 60.0
  cool_below_c: 60.0
steps:
  - speed_rpm: 338
    label: Fig. 5.4 0-5 bar run
    ramp:   # [time_s, pressure_bar]
      - [0.0, 0.3]
      - [1.7, 0.3]
      - [1.7, 2.0]
      - [6.3, 3.0]
      - [14.1, 4.0]
      - [18.6, 4.3]
      - [23.2, 4.7]
      - [26.6, 5.0]
      - [30.0, 4.3]
      - [44.1, 3.0]
      - [44.1, 0.0]
      - [50.0, 0.0]
