# The bench's operating point as measured by the CAN sensors.
std_msgs/Header header
float64 pressure_bar          # brake-line pressure [bar]
float64 speed_rpm             # disc rotational speed [rpm]
float64 disc_temperature_c    # disc surface temperature (IR) [degC]
bool stale                    # true when any of the three inputs is older than its staleness limit
