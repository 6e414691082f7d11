# The thesis's numbers that the CEA engine is calibrated on or checked against (copied as data from
# /work/shared/reference/thesis_facts.yaml, itself from the master thesis; sections in the comments).
# Used by cea_predictor.calibration and by the engine's tests; docs/cea.md says which is calibration, which check.
format: brake-bench-cea-thesis
version: 1
ema_free_free_hz:                        # chapter 3 (model inputs: component frequencies)
  disc: [932, 1510, 1784, 2026, 2356, 2630, 3676, 4934, 6330, 7856]
  pad: [3720, 5590, 7780]
  pad_population_mean_hz: [3769, 5539, 7433]
  carrier: [1008, 1654, 2626, 2900, 3480, 5720, 5950, 6846]
  caliper: [1836, 2812, 3122, 3484, 3910, 4694, 5104, 5932]
assembly_2bar_hz: [1816, 2686, 3630]     # section 3.4, measured on the disc at 2 bar (calibration)
assembly_tolerance_pct: 5.0              # the thesis's own FE-vs-EMA criterion (section 4.3)
baseline:                                # section 5.3, Fig. 5.8 (calibration of contact and clip parameters)
  conditions: {pressure_bar: 4.0, speed_rpm: 45.0, mu: 0.4}
  unstable_modes_hz: [881, 3514, 3786, 4325, 4358, 4363, 4639]
  disc_mode_hz: 3514                     # disc 5ND + caliper ears/fingers out of phase
  frequency_tolerance_pct: 3.0
friction_sweep: {mu: [0.2, 0.3, 0.4, 0.5, 0.6], trend: count of unstable modes does not fall as mu rises}   # Fig. 5.9
pressure_sweep:                          # section 6.1, Fig. 6.1, mu 0.4, 45 rpm
  pressure_bar: [2.0, 3.0, 4.0, 5.0, 6.0]
  disc_mode_unstable_bar: [3.0, 4.0]
  disc_mode_stable_bar: [2.0, 5.0, 6.0]
  frequency_shift_hz_3_to_4_bar: 10.0
material_sets: {suppress: [B, C], raises_real_part: D}    # section 6.2, Fig. 6.2, 4 bar 45 rpm mu 0.4
slot_study:                              # section 6.3, Fig. 6.4
  conditions: {pressure_bar: 4.0, speed_rpm: 80.0, mu: 0.6}
  cea_frequency_hz: {none: 3514, center: 3510, double: 3510}
  trend: both slot designs lower the real part of the unstable disc mode
  test_mean_frequency_hz: {none: 3472, center: 3448, double: 3304}
