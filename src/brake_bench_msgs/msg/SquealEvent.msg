# One squeal tone over its life: published at onset, while ongoing and at its end.
std_msgs/Header header        # stamp of the STFT frame that produced this update
uint32 event_id               # unique per detector run; the same for all updates of one event
string channel
uint8 STATE_ONSET=0
uint8 STATE_ONGOING=1
uint8 STATE_ENDED=2
uint8 state
builtin_interfaces/Time start # onset time
builtin_interfaces/Time end   # offset time (so far, while ongoing)
float64 duration_s            # end - start [s]
float64 frequency_hz          # frequency at peak level [Hz]
float64 frequency_min_hz      # lowest frequency over the event (drift) [Hz]
float64 frequency_max_hz      # highest frequency over the event (drift) [Hz]
float64 peak_spl_dba          # peak tone level, A-weighted [dB(A)] (audio); NaN for vibration
float64 peak_spl_db           # peak tone level [dB re 20 uPa (audio) or 1 m/s^2 (vibration)]
float64 prominence_db         # tone level over the local background at peak [dB]
uint8 harmonic_order          # 1 = fundamental, 2 = 2nd harmonic of fundamental_hz, ...
float64 fundamental_hz        # frequency of the fundamental this tone belongs to [Hz]
bool confirmed                # microphone and accelerometer agree on this tone
OperatingPoint operating_point  # operating point at the event's peak
