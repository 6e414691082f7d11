# Unstable modes predicted by the CEA table at an operating point.
std_msgs/Header header
float64 pressure_bar          # query brake-line pressure [bar]
float64 speed_rpm             # query disc speed [rpm]
float64 disc_temperature_c    # query disc temperature [degC]
float64 mu                    # friction coefficient used [-]
string table_id               # identifier of the CEA table (file name and content hash)
float64 grid_distance         # distance to the nearest grid point, in grid steps (0 = on a grid point)
bool outside_grid             # true when the query lies outside the table; modes are then empty, never extrapolated
UnstableMode[] unstable_modes
