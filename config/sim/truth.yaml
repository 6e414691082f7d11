# The simulated bench's "truth": what the real brake does, which the baseline CEA does not know.
#
# The plant asks this model, every truth_update_s of simulated time, which modes are unstable at the current
# brake-line pressure, disc speed and disc temperature, and how fast they grow (growth_per_s > 0). Unstable
# modes grow from the friction-noise floor to a limit cycle whose level rises with the growth rate; the disc
# radiates, so a mode's sound at the microphone scales with its disc participation.
#
# model: cea_engine      = cea_predictor.engine.solve(conditions, effects) with the effects below switched on
#
# The sim-to-real gap this truth makes (model: cea_engine), against the baseline CEA (all effects off; thesis
# chapter 5-6: disc mode 3514 Hz unstable at 3-4 bar, seven unstable modes, six of them clip modes; the engine's
# baseline: 3528 Hz, 7 unstable at 4 bar / 45 rpm / mu 0.4). Measured on the plant (10 seeds, 4 s hold):
#   * candidate effects (in the gap diagnosis's list), switched on in the truth:
#       material_damping 0.0008 (disc damping ratio; pads 10x, caliper/carrier/clips 3x): damps five of the six
#         clip modes the baseline calls unstable (3786, 4325, 4358, 4363, 4639 Hz) and narrows the disc mode's
#         window to about 3.0-4.3 bar of contact pressure; the 881 Hz clip mode stays unstable but has no disc
#         participation (< 0.01) and lies below the SAE J2521 band (1.25-16 kHz): silent at the microphone;
#       pad_scatter +200 Hz (the fitted pads' first bending 200 Hz above the 3720 Hz of the EMA pad): moves the
#         disc mode by < 5 Hz, keeps it unstable with the damping;
#       occasional pads (35 % of applications): another batch, more compressible (pad_compressibility 0.08 1/bar)
#         with pad_scatter +100 Hz: their disc 4ND mode (~2760 Hz in the engine) goes unstable at 3.7-4.2 bar
#         line pressure: the rarer events (thesis: 2 of 30, at 3.8-4.0 bar);
#   * bench terms, outside every CEA effect and the diagnosis's candidate list (the gap it must report as
#     unexplained): frequency_shift_hz disc 5ND -120 Hz (3528 -> ~3400 Hz) and disc 4ND -355 Hz (~2760 ->
#     ~2405 Hz; a far larger relative offset, 13 % vs 3.4 %, that no effect of the engine gives);
#     pressure_loss_bar 0.2 (seal/guide-pin friction: line pressure above contact pressure); speed bands
#     36-200 rpm (peak 55) and 250-420 rpm (peak 338, with the window 0.4 bar lower there, Fig. 5.4), and a
#     friction-velocity term (speed_growth_per_s: -7.5 1/s at 60-80 rpm, -14 at 90, -20 at 100-200 rpm) that
#     keeps squeal above 50 rpm to the window's centre (3.5-4.0 bar) and ends it by 100 rpm, as the thesis's
#     events thin out there (Fig. 5.7: more than half at 40-50 rpm, few at 60-85, none above 90):
#     the engine has no speed dependence, the bench squealed only at some speeds; growth_scale 4 and
#     growth_offset 7 1/s (what the reduced model's real parts grow into on the bench);
#   * result: squeal 3397-3410 Hz at 3.3-4.4 bar, 40-50 rpm, and at 3.5-4.0 bar, 60-90 rpm (10/10 applications
#     at 3.3-4.4 bar / 50 rpm, 91-96 dB; 0/10 at 3.0 bar, 5/10 weak at 4.6 bar from the ramp's pass through the
#     window; 0/10 at 30, 100, 150, 240 rpm), at 3.5 bar / 338 rpm, 2404-2437 Hz in about 20 % of applications at 3.7-4.2 bar; the 6800 Hz
#     tone is the limit cycle's 2nd harmonic (plant acoustics), not a mode.
# model: instability_map = the configured windows at the end (stand-in and fallback; no CEA needed)
#        auto            = cea_engine when cea_predictor.engine imports, else instability_map
model: cea_engine

# Truth with the CEA engine (model: cea_engine, the default): cea_predictor.engine.solve(conditions, effects) with
# the candidate effects below switched on, plus bench terms no CEA effect models (see the header and docs/drivers.md).
# growth = growth_scale * real_part_per_s - growth_offset_per_s (the reduced model's real parts are uncalibrated
# against the bench: a scale and a threshold of what grows into an audible limit cycle); then the bench terms:
# pressure_loss_bar (seal/guide-pin friction: the contact sees line pressure minus this), speed_windows_rpm
# (friction-driven growth only in sliding-speed bands, [low, peak, high]; the engine has no speed dependence),
# speed_growth_per_s (added to the friction-driven growth inside a band: [[rpm, 1/s], ...], linear between the
# points, 0 outside their range; negative where the friction's negative damping fades with sliding speed),
# frequency_shift_hz (per label prefix: the real parts' frequencies, unexplained by any candidate effect).
cea_engine:
  mu: 0.4
  pad_set: A
  slot: none
  method: modal                   # the engine's fast damped solver (within 0.5 Hz / 0.5 1/s of 'exact': tested)
  pressure_step_bar: 0.05         # engine grid, interpolated linearly (contact pressure)
  temperature_step_c: 10.0        # engine grid (disc temperature)
  engine_speed_rpm: 45.0          # the truth effects do not depend on speed: solved at this speed
  growth_scale: 4.0
  growth_offset_per_s: 7.0        # modes with real part < 1.75 1/s stay below the limit-cycle threshold
  frequency_limit_hz: 10000.0
  pressure_loss_bar: 0.2
  speed_windows_rpm: [[36, 55, 200], [250, 338, 420, -0.4]]   # [low, peak, high(, extra pressure loss bar)]
  speed_growth_per_s: [[50, 0.0], [60, -7.5], [80, -7.5], [90, -14.0], [100, -20.0], [200, -20.0]]  # [rpm, 1/s]
  speed_damping_per_s: 10.0
  frequency_shift_hz: {disc 5ND: -120.0, disc 4ND: -355.0}
  effects:                        # parameter values in the units of cea_predictor.effects.EFFECTS
    material_damping: 0.0008        # disc damping ratio [-] (pads 10x, caliper/carrier/clips 3x): 5 of 6 clips stable
    pad_scatter: 200.0              # pad_frequency_offset_hz [Hz]: the fitted pads' first bending 200 Hz above 3720
  occasional:                     # pads of another batch in some applications: their disc 4ND mode goes unstable
    label: disc 4ND
    band_hz: [2500, 2900]
    occurrence_probability: 0.35
    effects:                      # that batch: the truth's damping, more compressible, bending 100 Hz above 3720
      material_damping: 0.0008
      pad_compressibility: 0.08     # pad_stiffening_per_bar [1/bar]
      pad_scatter: 100.0            # pad_frequency_offset_hz [Hz]

# The configured stand-in: growth = growth_max_per_s * min(margin(p), margin(v), margin(T)), where a margin is
# 1 at the window's peak, 0 at its edges (low, high) and negative outside (down to -1). Frequencies drift
# linearly with pressure and temperature around the reference point.
instability_map:
  - label: clip 881
    frequency_hz: 881
    disc_participation: 0.05
    growth_max_per_s: -12
    pressure_bar: [2.0, 4.0, 6.0]
    speed_rpm: [0, 45, 200]
  - label: pad/carrier 2400
    frequency_hz: 2400
    disc_participation: 0.55
    growth_max_per_s: 20
    pressure_bar: [3.75, 3.9, 4.05]
    speed_rpm: [35, 50, 70]
    frequency_per_bar_hz: 15
    frequency_per_c_hz: -0.3
    occurrence_probability: 0.35
  - label: disc 5ND
    frequency_hz: 3400
    disc_participation: 0.70
    growth_max_per_s: 30
    pressure_bar: [3.3, 3.95, 4.3]
    speed_rpm: [36, 50, 92]
    temperature_c: [-20, 35, 110]
    frequency_per_bar_hz: 20
    frequency_per_c_hz: -0.4
  - label: disc 5ND
    # the same disc mode at high speed, as in the thesis's 0-5 bar run at 338 rpm (Fig. 5.4): squeal at 3-4 bar
    # on the way up and down, its frequency rising with pressure (about 3400 -> 3600 Hz toward 4 bar)
    frequency_hz: 3450
    disc_participation: 0.70
    growth_max_per_s: 20
    pressure_bar: [2.9, 3.5, 4.1]
    speed_rpm: [250, 338, 420]
    temperature_c: [-20, 35, 110]
    reference_pressure_bar: 3.5
    frequency_per_bar_hz: 120
    frequency_per_c_hz: -0.4
  - label: clip 3786
    frequency_hz: 3786
    disc_participation: 0.08
    growth_max_per_s: -10
    pressure_bar: [3.0, 4.0, 5.0]
    speed_rpm: [0, 45, 200]
  - label: clip 4325
    frequency_hz: 4325
    disc_participation: 0.06
    growth_max_per_s: -10
    pressure_bar: [3.0, 4.0, 5.0]
    speed_rpm: [0, 45, 200]
  - label: clip 4358
    frequency_hz: 4358
    disc_participation: 0.05
    growth_max_per_s: -10
    pressure_bar: [3.0, 4.0, 5.0]
    speed_rpm: [0, 45, 200]
  - label: clip 4363
    frequency_hz: 4363
    disc_participation: 0.06
    growth_max_per_s: 8
    pressure_bar: [3.6, 4.0, 4.4]
    speed_rpm: [30, 45, 60]
  - label: clip 4639
    frequency_hz: 4639
    disc_participation: 0.05
    growth_max_per_s: -10
    pressure_bar: [3.0, 4.0, 5.0]
    speed_rpm: [0, 45, 200]
