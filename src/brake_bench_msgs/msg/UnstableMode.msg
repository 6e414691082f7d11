# One complex eigenvalue of the brake model: lambda = real_part_per_s + i*2*pi*frequency_hz.
float64 frequency_hz          # imaginary part / (2 pi) [Hz]
float64 real_part_per_s       # real part (growth rate if > 0) [1/s]
float64 damping_ratio         # -real / |lambda| [-]; negative means unstable
string label                  # dominant component, e.g. "disc 5ND", "clip", "pad bending"
float64 disc_participation    # share of the mode's kinetic energy in the disc [0..1]
