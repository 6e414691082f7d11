# Brake model file of the thesis's brake (light commercial vehicle, sliding caliper, grey cast iron disc): one file
# per brake (config/brakes/), read by cea_predictor.model.BrakeModel; derivation and meaning in docs/cea.md, how to
# build one for another brake from its EMA (`brake-bench model calibrate`) in docs/ema.md.
# Every value says where it comes from: [EMA] thesis chapter 3 tables, [T4.1] thesis Table 4.1,
# [geom] estimated geometry of an LCV brake (not in the thesis), [cal] calibrated (docs/cea.md, section Calibration).
format: brake-bench-cea-model
version: 1
name: thesis LCV brake (sliding caliper, grey cast iron disc)
reference: {pressure_bar: 4.0, speed_rpm: 45.0, mu: 0.4, disc_temperature_c: 35.0}   # thesis baseline CEA
max_frequency_hz: 10000.0         # component modes kept in the subspace (the thesis's CEA range)
piston_area_m2: 2.29e-3           # [geom] 54 mm piston: clamp force = pressure x area

disc:
  modal_mass_kg: 1.9              # [geom] ~7.6 kg disc, ring modal mass of ND modes
  friction_radius_m: 0.125        # [geom] mean friction radius
  thickness_m: 0.011              # [cal] friction lever of the out-of-plane modes (2 x surface offset)
  inner_row_amplitude: 0.75       # [geom] out-of-plane ND shape at the inner contact row relative to the outer row
  youngs_temperature_coefficient_per_k: -2.0e-4   # grey cast iron E(T), reference 20 degC
  ema_temperature_c: 20.0         # [EMA] the free-free disc frequencies were measured at room temperature
  # [EMA] Table 3.1, free-free. Assignment to nodal diameters is this model's reading of the table (docs/cea.md).
  nodal_diameter_modes_hz: {2: 932.0, 3: 1784.0, 4: 2630.0, 5: 3676.0, 6: 4934.0, 7: 6330.0, 8: 7856.0}
  other_modes_hz: [1510.0, 2026.0, 2356.0]   # [EMA] not out-of-plane ND modes: no contact participation
  mounting_stiffening: 0.0        # [cal] hub bolting: f = f_free * sqrt(1 + c / n^2)
  # [cal] assembly factor and relative cos/sin split of each ND doublet in the assembly: the hub/hat constraint and
  # the asymmetry (bolt holes, caliper and carrier) that the reduced model does not resolve (docs/cea.md)
  assembly_factor: {2: 1.0, 3: 1.0, 4: 1.0, 5: 0.947, 6: 1.0, 7: 1.0, 8: 1.0}
  doublet_split: {2: 0.0263, 3: 0.0315, 4: 0.0063, 5: -0.006, 6: 0.0270, 7: 0.0197, 8: 0.0320}
  nd_law_exponent: 1.72           # fit of f(n) over n = 2..8, used only to add modes above 8 ND (convergence study)

pad:
  mass_kg: 0.45                   # [geom] back plate + friction material
  length_m: 0.1234               # [cal] pad arc length (sets the contact's wave-number filter, docs/cea.md)
  width_m: 0.050                  # [geom] radial width
  friction_layer_thickness_m: 0.010   # [geom]
  surface_offset_m: 0.008         # [geom] centre of mass to friction surface
  modes_hz: {bending: 3720.0, torsion: 5590.0, bending2: 7780.0}   # [EMA] one pad, shim removed
  friction_layer_bending_share: 0.3   # [geom] share of pad bending/torsion stiffness carried by the friction layer
  modulus_z_pa: 5.8e+7           # [cal] friction material out-of-plane modulus Ez of set A (effective)
  contact_points: {along: 7, across: 2}

contact:                          # pad/disc contact from the pressure step
  stiffness_ref_n_per_m3: 1.75e+11   # [cal] contact stiffness per area at the reference pressure
  pressure_exponent: 1.0          # [cal] k ~ p^beta (rough-surface contact)
  area_fraction_min: 0.71         # [cal] share of the pad length in contact at vanishing pressure
  area_pressure_scale_bar: 2.95    # [cal] contact length grows as 1 - exp(-p / scale)
  area_edge_width: 0.08           # smoothness of the contact edge, share of the pad half-length

caliper:
  modes_hz: [1836.0, 2812.0, 3122.0, 3484.0, 3910.0, 4694.0, 5104.0, 5932.0]   # [EMA] caliper table
  # mode-shape amplitudes [1/sqrt(kg)] at piston (inner pad centre), leading finger, trailing finger (outer pad)
  amplitudes: [[0.05, 0.05, 0.05], [0.05, 0.05, -0.05], [0.05, 0.05, 0.05], [0.1, 0.6, 0.6],
               [0.05, 0.05, 0.05], [0.05, 0.05, -0.05], [0.05, 0.05, 0.05], [0.05, 0.05, -0.05]]
  # tangential mode-shape amplitudes [1/sqrt(kg)] at the same three points (the stuck back-plate interfaces)
  tangential_amplitudes: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.5, 0.5],
                          [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
  tangential_stiffness_ref_n_per_m: 5.0e+7   # [cal] stick stiffness of each piston/finger interface at 4 bar
  finger_position_m: 0.035        # [geom] fingers at +-35 mm from the pad centre
  piston_stiffness_ref_n_per_m: 3.4e+8   # [cal] piston/back plate contact at the reference pressure
  finger_stiffness_ref_n_per_m: 1.7e+8   # [cal] each finger/back plate contact at the reference pressure
  pressure_exponent: 0.6          # [cal]

carrier:
  modes_hz: [1008.0, 1654.0, 2626.0, 2900.0, 3480.0, 5720.0, 5950.0, 6846.0]   # [EMA] Table 3.2
  amplitudes: [[0.3, 0.3], [0.3, -0.3], [0.3, 0.3], [0.3, -0.3], [0.3, 0.3], [0.3, -0.3], [0.3, 0.3], [0.3, -0.3]]
  abutment_stiffness_n_per_m: 1.0e+7   # [geom] pad ear to carrier abutment through the clip, tangential

clips:                            # pad-to-carrier clip modes: local 2-DOF cells (tangential, normal), Hoffmann-type
  mass_kg: 0.02                   # [geom] clip leaf plus pad ear
  pressure_exponent: 0.6          # ear contact stiffness ~ p^beta, as the pad/disc contact
  # [cal] baseline CEA: frequency at 4 bar / mu 0.4, friction threshold at 4 bar, growth rate at mu 0.6
  cells:
    - {name: outer leading, pad: outer, edge: leading, frequency_hz: 881.0, threshold_mu: 0.18, growth_at_mu06_per_s: 25.0}
    - {name: inner leading, pad: inner, edge: leading, frequency_hz: 3786.0, threshold_mu: 0.33, growth_at_mu06_per_s: 60.0}
    - {name: outer trailing, pad: outer, edge: trailing, frequency_hz: 4325.0, threshold_mu: 0.28, growth_at_mu06_per_s: 70.0}
    - {name: inner trailing, pad: inner, edge: trailing, frequency_hz: 4358.0, threshold_mu: 0.36, growth_at_mu06_per_s: 55.0}
    - {name: outer leading tab, pad: outer, edge: leading, frequency_hz: 4363.0, threshold_mu: 0.24, growth_at_mu06_per_s: 65.0}
    - {name: inner leading tab, pad: inner, edge: leading, frequency_hz: 4639.0, threshold_mu: 0.31, growth_at_mu06_per_s: 60.0}
    - {name: outer trailing tab, pad: outer, edge: trailing, frequency_hz: 2420.0, threshold_mu: 0.47, growth_at_mu06_per_s: 40.0}
    - {name: inner trailing tab, pad: inner, edge: trailing, frequency_hz: 6790.0, threshold_mu: 0.55, growth_at_mu06_per_s: 40.0}

pad_sets:                         # [T4.1] friction material parameter sets, relative to set A
  A: {Ex_Ey: 1.00, Ez: 1.00, Gxz_Gyz: 1.00, Gxy: 1.00}
  B: {Ex_Ey: 1.00, Ez: 1.66, Gxz_Gyz: 0.91, Gxy: 1.00}
  C: {Ex_Ey: 1.08, Ez: 0.55, Gxz_Gyz: 1.00, Gxy: 1.08}
  D: {Ex_Ey: 1.00, Ez: 1.11, Gxz_Gyz: 1.00, Gxy: 1.00}

slots:                            # thesis section 6.3: 3 mm wide, 3 mm deep, across the friction material
  width_m: 0.003
  depth_m: 0.003
  positions_m: {none: [], center: [0.0], double: [-0.0183, 0.0183]}   # [geom] double slot at the pad thirds
