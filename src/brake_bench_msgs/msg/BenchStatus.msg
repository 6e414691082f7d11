# State of the bench controller.
std_msgs/Header header
uint8 STATE_IDLE=0
uint8 STATE_SETTLING_SPEED=1
uint8 STATE_APPLYING=2
uint8 STATE_HOLDING=3
uint8 STATE_RAMPING=4
uint8 STATE_RELEASING=5
uint8 STATE_COOLING=6
uint8 STATE_DONE=7
uint8 STATE_STOPPED=8         # stopped by request
uint8 STATE_FAULT=9           # stopped by an interlock; reason in message
uint8 state
string state_name
string matrix_name
string run_id
uint32 step_index             # 0-based index of the current step
uint32 step_count
float64 progress              # share of the matrix done [0..1]
float64 pressure_setpoint_bar # commanded brake-line pressure [bar]
float64 speed_setpoint_rpm    # commanded disc speed [rpm]
string message                # human-readable detail, e.g. the interlock that tripped
