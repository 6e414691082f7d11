# Parameters of every node of the brake bench, in ROS 2 parameter-file format
# (load with --ros-args --params-file config/bench.yaml). One section per node name.
# Units are in the parameter names (_bar, _rpm, _c, _hz, _s ...).

# Bring-up: the processes `brake-bench up` starts, each as "node_name=python.module" (run as python -m).
brake_bench_up:
  ros__parameters:
    nodes:
      - "bench_drivers=brake_bench_drivers.nodes.bench_drivers"
      - "squeal_detector=squeal_detector.nodes.detector"
      - "cea_predictor=cea_predictor.nodes.predictor"
      - "bench_controller=brake_bench.nodes.controller"
      - "bench_recorder=brake_bench.nodes.recorder"
    startup_timeout_s: 20.0     # how long a node may take to appear on the graph
    shutdown_timeout_s: 10.0    # SIGINT, then SIGTERM, then SIGKILL after this long

# Bench controller (docs/controller.md): runs test matrices from config/matrices/ (thesis Fig. 5.1) through the
# drivers' /bench/set_setpoints; step timing on the node clock (sim time in simulation), interlocks on wall time.
bench_controller:
  ros__parameters:
    matrices_dir: ""              # "" = $BRAKE_BENCH_ROOT/config/matrices
    update_rate_hz: 20.0          # sequencing and interlock check rate (steady clock) [Hz]
    status_rate_hz: 4.0           # /bench/status at least this often, and on every change [Hz]
    stale_pressure_s: 0.5         # interlock: no /bench/pressure for this long [s]
    stale_speed_s: 0.5            # interlock: no /bench/operating_point (speed) for this long [s]
    stale_temperature_s: 2.0      # interlock: no /bench/disc_temperature for this long [s]
    max_pressure_bar: 8.0         # interlock: over-pressure [bar] (Keller gauge range 16 bar; bench limit 10 bar)
    max_speed_rpm: 400.0          # interlock: over-speed [rpm]
    max_temperature_c: 150.0      # interlock: over-temperature [degC]
    setpoint_timeout_s: 1.0       # a /bench/set_setpoints call not answered by then is given up [s]
    setpoint_refresh_s: 0.5       # setpoints are re-sent at least this often while commanded [s]
    watch_diagnostics: [""]       # /diagnostics status name prefixes whose ERROR/STALE trips ("" = every status)
    ignore_diagnostics: ["bench_controller", "bench_recorder", "bench_player", "squeal_detector", "cea_predictor"]

# Recorder (docs/recorder.md): every bench topic to split rosbag2 MCAP bags; a hard kill loses at most split_s.
bench_recorder:
  ros__parameters:
    output: ""                    # recording folder; "" = recordings/bench_<date>_<time>
    topics:                       # typed entries are subscribed at once; others when they appear on the graph
      - "/bench/audio=brake_bench_msgs/msg/SignalChunk"
      - "/bench/vibration=brake_bench_msgs/msg/SignalChunk"
      - "/bench/operating_point=brake_bench_msgs/msg/OperatingPoint"
      - "/bench/pressure=sensor_msgs/msg/FluidPressure"
      - "/bench/disc_temperature=sensor_msgs/msg/Temperature"
      - "/bench/status=brake_bench_msgs/msg/BenchStatus"
      - "/bench/squeal/peaks=brake_bench_msgs/msg/SpectrumPeaks"
      - "/bench/squeal/events=brake_bench_msgs/msg/SquealEvent"
      - "/bench/cea/prediction=brake_bench_msgs/msg/CeaPrediction"
      - "/diagnostics=diagnostic_msgs/msg/DiagnosticArray"
      - "/clock=rosgraph_msgs/msg/Clock"
    topic_prefixes: ["/bench/"]   # plus any other topic under these
    exclude_topics: [""]
    split_s: 5.0                  # new bag every this many wall seconds: the most a SIGKILL can lose [s]
    split_bytes: 0                # or after this many bytes (0 = no size limit)
    queue_depth: 1000             # DDS history depth per subscription (messages)
    discovery_period_s: 0.5       # how often the graph is searched for new topics [s]

# Player (docs/recorder.md): republishes a recording with /clock; run the other nodes with use_sim_time.
bench_player:
  ros__parameters:
    bag: ""                       # recording folder or bag to play
    rate: 1.0                     # playback speed (1.0 = real time)
    topics: [""]                  # topics to play ("" = all but exclude_topics)
    exclude_topics: ["/clock", "/bench/squeal/peaks", "/bench/squeal/events", "/bench/cea/prediction", "/rosout", "/parameter_events"]
    publish_clock: true           # publish /clock from bag time
    clock_period_s: 0.01          # /clock publishing period (wall) [s]
    wait_for_subscribers: ["/bench/audio"]   # wait until these have a subscriber before playing
    wait_timeout_s: 20.0          # ... at most this long [s]
    linger_s: 1.0                 # keep publishers alive this long after the last message [s]

