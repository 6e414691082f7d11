# A block of calibrated samples from one DAQ channel (microphone or accelerometer).
# header.stamp is the time of the first sample in data.
std_msgs/Header header
string channel                # e.g. "audio", "vibration"
string unit                   # physical unit of data: "Pa" or "m/s^2"
float64 sample_rate_hz        # samples per second [Hz]
uint64 first_sample_index     # running index of data[0] since the stream started; a jump means dropped chunks
float64 full_scale            # sensor/DAQ full scale in unit; |sample| >= full_scale is clipped; 0 = unknown
float32[] data                # calibrated samples [unit]
