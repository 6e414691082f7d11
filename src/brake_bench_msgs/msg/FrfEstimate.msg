# The live ema mode's averaged FRFs after a hit (modal_analysis.nodes.ema), one message per judged hit;
# the arrays are empty until a hit is usable.
# header is that of the SignalChunk that completed the hit (DAQ time).
std_msgs/Header header
string driving_point          # where the hammer hits, e.g. "1+Z"
string[] points               # response point of each FRF row, e.g. ["1+Z", "5+Z"]
string estimator              # "H1" or "H2"
float64[] frequency_hz        # frequency axis (f) [Hz]
float32[] frf_real            # accelerance, real part, rows of points, (points x f) row-major [m/s^2/N]
float32[] frf_imag            # accelerance, imaginary part, (points x f) [m/s^2/N]
float32[] coherence           # ordinary coherence, (points x f) [-]
uint32 hits_used              # hits in the average
string[] rejected             # every hit left out so far: "NAME: REASON" (double hit, overload)
string hit                    # the hit this message follows
string verdict                # "used" or why it was rejected
