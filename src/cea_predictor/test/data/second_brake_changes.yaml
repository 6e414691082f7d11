# The second brake of the EMA-to-model test: the thesis brake (config/brakes/thesis_lcv.yaml) with its component
# frequencies and joint parameters changed by 5-15 %. Each entry: dotted path in the model file -> factor.
# Component damping ratios of the truth are set under damping_ratios by the test (see test_model_calibration.py).
format: brake-bench-test-brake-changes
version: 1
factors:
  # disc (every ND and other mode, 5-10 %, order kept)
  disc.nodal_diameter_modes_hz.2: 1.06
  disc.nodal_diameter_modes_hz.3: 1.07
  disc.nodal_diameter_modes_hz.4: 1.08
  disc.nodal_diameter_modes_hz.5: 1.07
  disc.nodal_diameter_modes_hz.6: 1.06
  disc.nodal_diameter_modes_hz.7: 1.05
  disc.nodal_diameter_modes_hz.8: 1.05
  disc.other_modes_hz.0: 1.08
  disc.other_modes_hz.1: 1.06
  disc.other_modes_hz.2: 1.05
  # pad (-8 to -12 %)
  pad.modes_hz.bending: 0.92
  pad.modes_hz.torsion: 0.90
  pad.modes_hz.bending2: 0.88
  # caliper (+6 %) and carrier (-5 to -7 %), every mode
  caliper.modes_hz: 1.06
  carrier.modes_hz: 0.94
  # joints and contacts
  pad.modulus_z_pa: 1.12
  contact.stiffness_ref_n_per_m3: 1.10
  caliper.finger_stiffness_ref_n_per_m: 0.92
  clips.cells.frequency_hz: 1.05
