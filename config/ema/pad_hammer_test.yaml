# A simulated impact-hammer test of the thesis brake's pad, free-free (the DAQ driver's backend: hammer).
# Column 0 of the DAQ is the hammer's force, columns 1-6 the points of the pad's 2 x 3 grid (docs/ema.md).
format: brake-bench-hammer-test
version: 1
model: ""                 # brake model file ("" = the thesis brake, config/brakes/thesis_lcv.yaml)
component: pad            # disc | pad | caliper | carrier | assembly (with pressure_bar)
points: ["1+Z", "2+Z", "3+Z", "4+Z", "5+Z", "6+Z"]
hits: 8
hit_interval_s: 0.5       # [s]
lead_in_s: 2.0            # noise before the first hit [s]: time for the recorder and the ema node to subscribe
double_hit: 2             # the third hit has a second impact
overload: 5               # the sixth is struck 3x too hard
noise: 3.0e-4             # relative to each channel's peak
seed: 1
