# The bench's own DBC (bench.dbc, thesis section 5.2.1) as a CAN signal map: which message and signal carries
# each bench quantity, and the integrity checks of each message. A user's DBC plugs in with a map of its own
# (can_driver parameter can_map); units are converted from the DBC's (bar, kPa, psi; rpm, 1/min, rad/s; degC, K).
format: brake_bench can map 1
dbc: bench.dbc
inputs:
  pressure: {message: LINE_PRESSURE, signal: LinePressure}
  speed: {message: DISC_SPEED, signal: DiscSpeed}
  temperature: {message: DISC_TEMPERATURE, signal: DiscTemperature}
setpoints:
  pressure: {message: PRESSURE_SETPOINT, signal: PressureSetpoint}
  speed: {message: SPEED_SETPOINT, signal: SpeedSetpoint}
messages:
  LINE_PRESSURE: {counter: PressureCounter}
  DISC_SPEED: {counter: SpeedCounter}
  DISC_TEMPERATURE: {counter: TemperatureCounter}
  PRESSURE_SETPOINT: {counter: PressureSetpointCounter}
  SPEED_SETPOINT: {counter: SpeedSetpointCounter}
