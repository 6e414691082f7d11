# The second brake of the EMA-to-model test (test_model_calibration.second_brake): the thesis brake with the
# changes of second_brake_changes.yaml and EMA damping ratios. Generated; used by docs/ema.md and demo --model.
format: brake-bench-cea-model
version: 1
name: 'second brake (test data: thesis brake changed 5-15 %)'
reference:
  pressure_bar: 4.0
  speed_rpm: 45.0
  mu: 0.4
  disc_temperature_c: 35.0
max_frequency_hz: 10000.0
piston_area_m2: 0.00229
disc:
  modal_mass_kg: 1.9
  friction_radius_m: 0.125
  thickness_m: 0.011
  inner_row_amplitude: 0.75
  youngs_temperature_coefficient_per_k: -0.0002
  nodal_diameter_modes_hz:
    2: 987.9200000000001
    3: 1908.88
    4: 2840.4
    5: 3933.32
    6: 5230.04
    7: 6646.5
    8: 8248.800000000001
  other_modes_hz:
  - 1630.8000000000002
  - 2147.56
  - 2473.8
  mounting_stiffening: 0.0
  assembly_factor:
    2: 1.0
    3: 1.0
    4: 1.0
    5: 0.947
    6: 1.0
    7: 1.0
    8: 1.0
  doublet_split:
    2: 0.0263
    3: 0.0315
    4: 0.0063
    5: -0.006
    6: 0.027
    7: 0.0197
    8: 0.032
  nd_law_exponent: 1.72
pad:
  mass_kg: 0.45
  length_m: 0.1234
  width_m: 0.05
  friction_layer_thickness_m: 0.01
  surface_offset_m: 0.008
  modes_hz:
    bending: 3422.4
    torsion: 5031.0
    bending2: 6846.4
  friction_layer_bending_share: 0.3
  modulus_z_pa: 64960000.00000001
  contact_points:
    along: 7
    across: 2
contact:
  stiffness_ref_n_per_m3: 192500000000.00003
  pressure_exponent: 1.0
  area_fraction_min: 0.71
  area_pressure_scale_bar: 2.95
  area_edge_width: 0.08
caliper:
  modes_hz:
  - 1946.16
  - 2980.7200000000003
  - 3309.32
  - 3693.04
  - 4144.6
  - 4975.64
  - 5410.240000000001
  - 6287.92
  amplitudes:
  - - 0.05
    - 0.05
    - 0.05
  - - 0.05
    - 0.05
    - -0.05
  - - 0.05
    - 0.05
    - 0.05
  - - 0.1
    - 0.6
    - 0.6
  - - 0.05
    - 0.05
    - 0.05
  - - 0.05
    - 0.05
    - -0.05
  - - 0.05
    - 0.05
    - 0.05
  - - 0.05
    - 0.05
    - -0.05
  tangential_amplitudes:
  - - 0.0
    - 0.0
    - 0.0
  - - 0.0
    - 0.0
    - 0.0
  - - 0.0
    - 0.0
    - 0.0
  - - 0.0
    - 0.5
    - 0.5
  - - 0.0
    - 0.0
    - 0.0
  - - 0.0
    - 0.0
    - 0.0
  - - 0.0
    - 0.0
    - 0.0
  - - 0.0
    - 0.0
    - 0.0
  tangential_stiffness_ref_n_per_m: 50000000.0
  finger_position_m: 0.035
  piston_stiffness_ref_n_per_m: 340000000.0
  finger_stiffness_ref_n_per_m: 156400000.0
  pressure_exponent: 0.6
carrier:
  modes_hz:
  - 947.52
  - 1554.76
  - 2468.44
  - 2726.0
  - 3271.2
  - 5376.799999999999
  - 5593.0
  - 6435.24
  amplitudes:
  - - 0.3
    - 0.3
  - - 0.3
    - -0.3
  - - 0.3
    - 0.3
  - - 0.3
    - -0.3
  - - 0.3
    - 0.3
  - - 0.3
    - -0.3
  - - 0.3
    - 0.3
  - - 0.3
    - -0.3
  abutment_stiffness_n_per_m: 10000000.0
clips:
  mass_kg: 0.02
  pressure_exponent: 0.6
  cells:
  - name: outer leading
    pad: outer
    edge: leading
    frequency_hz: 925.0500000000001
    threshold_mu: 0.18
    growth_at_mu06_per_s: 25.0
  - name: inner leading
    pad: inner
    edge: leading
    frequency_hz: 3975.3
    threshold_mu: 0.33
    growth_at_mu06_per_s: 60.0
  - name: outer trailing
    pad: outer
    edge: trailing
    frequency_hz: 4541.25
    threshold_mu: 0.28
    growth_at_mu06_per_s: 70.0
  - name: inner trailing
    pad: inner
    edge: trailing
    frequency_hz: 4575.900000000001
    threshold_mu: 0.36
    growth_at_mu06_per_s: 55.0
  - name: outer leading tab
    pad: outer
    edge: leading
    frequency_hz: 4581.150000000001
    threshold_mu: 0.24
    growth_at_mu06_per_s: 65.0
  - name: inner leading tab
    pad: inner
    edge: leading
    frequency_hz: 4870.95
    threshold_mu: 0.31
    growth_at_mu06_per_s: 60.0
  - name: outer trailing tab
    pad: outer
    edge: trailing
    frequency_hz: 2541.0
    threshold_mu: 0.47
    growth_at_mu06_per_s: 40.0
  - name: inner trailing tab
    pad: inner
    edge: trailing
    frequency_hz: 7129.5
    threshold_mu: 0.55
    growth_at_mu06_per_s: 40.0
pad_sets:
  A:
    Ex_Ey: 1.0
    Ez: 1.0
    Gxz_Gyz: 1.0
    Gxy: 1.0
  B:
    Ex_Ey: 1.0
    Ez: 1.66
    Gxz_Gyz: 0.91
    Gxy: 1.0
  C:
    Ex_Ey: 1.08
    Ez: 0.55
    Gxz_Gyz: 1.0
    Gxy: 1.08
  D:
    Ex_Ey: 1.0
    Ez: 1.11
    Gxz_Gyz: 1.0
    Gxy: 1.0
slots:
  width_m: 0.003
  depth_m: 0.003
  positions_m:
    none: []
    center:
    - 0.0
    double:
    - -0.0183
    - 0.0183
damping_ratios:
  disc.nodal_diameter_modes_hz.2: 0.0012
  disc.other_modes_hz.0: 0.00132
  disc.nodal_diameter_modes_hz.3: 0.0014399999999999999
  disc.other_modes_hz.1: 0.0012
  disc.other_modes_hz.2: 0.00132
  disc.nodal_diameter_modes_hz.4: 0.0014399999999999999
  disc.nodal_diameter_modes_hz.5: 0.0012
  disc.nodal_diameter_modes_hz.6: 0.00132
  disc.nodal_diameter_modes_hz.7: 0.0014399999999999999
  disc.nodal_diameter_modes_hz.8: 0.0012
  pad.modes_hz.bending: 0.02
  pad.modes_hz.torsion: 0.022000000000000002
  pad.modes_hz.bending2: 0.024
  caliper.modes_hz.0: 0.005
  caliper.modes_hz.1: 0.0055000000000000005
  caliper.modes_hz.2: 0.006
  caliper.modes_hz.3: 0.005
  caliper.modes_hz.4: 0.0055000000000000005
  caliper.modes_hz.5: 0.006
  caliper.modes_hz.6: 0.005
  caliper.modes_hz.7: 0.0055000000000000005
  carrier.modes_hz.0: 0.003
  carrier.modes_hz.1: 0.0033000000000000004
  carrier.modes_hz.2: 0.0036
  carrier.modes_hz.3: 0.003
  carrier.modes_hz.4: 0.0033000000000000004
  carrier.modes_hz.5: 0.0036
  carrier.modes_hz.6: 0.003
  carrier.modes_hz.7: 0.0033000000000000004
