# Campaign matrix of the gap diagnosis's blind validation (`brake-bench gap validate`, `sim campaign`).
# Wider than the thesis's campaign on purpose: the effects leave their footprints along pressure (pad
# compressibility), temperature (pad modulus, friction vs temperature) and speed (friction-velocity slope),
# so the matrix spans 2-5 bar, 30-120 rpm and three disc temperatures (the bench conditions the disc to each
# before the application). 5 x 3 x 3 cells x 2 repeats = 90 brake applications.
name: gap_validation
description: Gap-validation campaign, 5 pressures x 3 speeds x 3 disc temperatures, 2 repeats (90 applications)
repeats: 2
grid:
  pressures_bar: [2.0, 3.0, 3.5, 4.0, 5.0]
  speeds_rpm: [120, 60, 30]
  temperatures_c: [30, 60, 90]
