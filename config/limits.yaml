# The bench's interlock limits: one set, read once by every node that commands or watches the actuators
# (bench_config.limits). The drivers refuse any setpoint above them whoever sends it; the controller refuses a
# matrix that would exceed them and trips a run when a measurement does (docs/controller.md).
max_pressure_bar: 8.0       # over-pressure [bar] (Keller gauge range 16 bar, hydraulics rated 10 bar)
max_speed_rpm: 400.0        # over-speed [rpm]
max_temperature_c: 150.0    # over-temperature of the disc [degC]
released_below_bar: 0.3     # the brake counts as released below this pressure (shutdown confirmation) [bar]
