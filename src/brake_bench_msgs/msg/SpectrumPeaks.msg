# Tonal peaks of one STFT frame of one channel. header.stamp is the centre of the frame.
std_msgs/Header header
string channel
string level_reference        # reference of the dB levels: "20 uPa" (audio) or "1 m/s^2" (vibration)
float64 frequency_resolution_hz   # STFT bin spacing [Hz]
float64 frame_duration_s      # window length [s]
float64[] frequencies_hz      # interpolated peak frequencies [Hz]
float64[] levels_db           # tone levels [dB re level_reference]
float64[] levels_dba          # A-weighted tone levels [dB(A)] (audio only; empty otherwise)
float64[] prominences_db      # tone level above the local background [dB]
float64 overall_db            # overall level in the analysed band [dB re level_reference]
float64 overall_dba           # overall A-weighted level [dB(A)] (audio only; NaN otherwise)
uint8 QUALITY_OK=0
uint8 QUALITY_NAN=1           # the frame contained NaN samples (zeroed, levels unreliable)
uint8 QUALITY_CLIPPED=2       # the frame contained clipped samples
uint8 QUALITY_GAP=3           # the frame follows a gap in the sample indices
uint8 quality
