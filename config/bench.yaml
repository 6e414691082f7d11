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
      # optional: the Foxglove live view (docs/live.md); or run it beside the graph (python -m bench_live.nodes.bridge)
      # - "bench_live_bridge=bench_live.nodes.bridge"
    startup_timeout_s: 20.0     # how long a node may take to appear on the graph
    shutdown_timeout_s: 10.0    # SIGINT, then SIGTERM, then SIGKILL after this long (per stage)
    stop_first: ["bench_controller"]   # stopped first, waited for: the controller confirms the release
    stop_last: ["bench_drivers", "can_driver", "daq_driver"]   # stopped last: the drivers report until the end

# Bench controller (docs/controller.md): runs test matrices from config/matrices/ (thesis Fig. 5.1) through the
# drivers' /bench/set_setpoints; step timing and staleness on the node clock (sim time in simulation).
# Over-pressure, over-speed and over-temperature limits: config/limits.yaml (one set, the drivers enforce it too).
bench_controller:
  ros__parameters:
    matrix_dirs: [""]             # folders a /bench/start_run matrix name is looked up in ("" = config/matrices)
    max_steps: 5000               # bound on brake applications per matrix (SAE J2521 ~2,000; thesis campaign 63)
    max_bench_time_s: 259200.0    # bound on a matrix's nominal bench time without cool-down (72 h) [s]
    max_matrix_bytes: 262144      # bound on a matrix file's size [bytes]
    shutdown_release_timeout_s: 5.0   # on exit: wait this long for the drivers to report the release [s]
    update_rate_hz: 20.0          # sequencing and interlock check rate (steady clock) [Hz]
    status_rate_hz: 4.0           # /bench/status at least this often, and on every change [Hz]
    stale_pressure_s: 0.5         # interlock: no /bench/pressure for this long [s]
    stale_speed_s: 0.5            # interlock: no /bench/operating_point (speed) for this long [s]
    stale_temperature_s: 2.0      # interlock: no /bench/disc_temperature for this long [s]
    clock_stale_s: 0.75           # interlock (sim time only): /clock not advancing for this long, wall time [s]
    setpoint_timeout_s: 1.0       # a /bench/set_setpoints call not answered by then is given up [s]
    setpoint_refresh_s: 0.5       # setpoints are re-sent at least this often while commanded [s]
    trip_on_stale_flag: false     # also trip on OperatingPoint.stale (the drivers' own, much shorter limits)
    watch_diagnostics: [""]       # /diagnostics status name prefixes whose ERROR/STALE trips ("" = every status)
    ignore_diagnostics: ["bench_controller", "bench_recorder", "bench_player", "squeal_detector", "cea_predictor"]

# Viewer relay (docs/controller.md, "Opening the bench to a second PC"): not started by default; add
# "bench_viewer_relay=brake_bench_ros.viewer_relay" to brake_bench_up.nodes and set viewer_address to let a second
# PC view these topics on viewer_domain_id. One way: nothing on that domain can command the bench.
bench_viewer_relay:
  ros__parameters:
    viewer_address: ""            # IPv4 address of the bench's LAN interface the viewers reach ("" = refuse to start)
    viewer_domain_id: 101         # the viewers' ROS_DOMAIN_ID (never the bench's own)
    topics:
      - "/bench/status=brake_bench_msgs/msg/BenchStatus"
      - "/bench/operating_point=brake_bench_msgs/msg/OperatingPoint"
      - "/bench/pressure=sensor_msgs/msg/FluidPressure"
      - "/bench/disc_temperature=sensor_msgs/msg/Temperature"
      - "/bench/squeal/events=brake_bench_msgs/msg/SquealEvent"
      - "/diagnostics=diagnostic_msgs/msg/DiagnosticArray"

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

# Simulated bench (brake_bench_drivers.nodes.bench_drivers): the plant, with can_driver and daq_driver in its process.
bench_drivers:
  ros__parameters:
    seed: 0                       # the plant's random seed (deterministic runs)
    real_time_factor: 1.0         # simulated seconds per wall second; 0 = as fast as possible
    publish_clock: true           # publish /clock (the drivers then use sim time)
    clock_period_s: 0.02          # /clock every this many simulated seconds
    duration_s: 0.0               # stop the plant after this much simulated time (0 = run until stopped)
    max_driver_lag_s: 0.075       # the plant waits while the CAN driver's publishing lags more than this [sim s]
    max_driver_wait_s: 2.0        # ... but at most this long per chunk [wall s] (then counted as a timeout)
    plant_config: ""              # YAML with a `plant:` mapping ("" = built-in defaults, see docs/drivers.md)
    truth_path: ""                # truth model YAML ("" = config/sim/truth.yaml)
    truth_model: ""               # override the file's model: auto | cea_engine | instability_map
    inject_faults: [""]           # staged hardware faults "kind@plant_time_s" (tests), e.g. "nan_audio@2.0"

# CAN driver: pressure, speed, disc temperature in; pressure and speed setpoints out (config/can/bench.dbc).
# /bench/set_setpoints refuses anything above config/limits.yaml (the DBC allows 0-16 bar) from any caller.
can_driver:
  ros__parameters:
    can_map: ""                   # CAN signal map (config/can/*.yaml: DBC, messages/signals per quantity, counters,
                                  # CRCs, timeouts); "" = config/can/bench_map.yaml with dbc_path
    dbc_path: ""                  # "" = the map's DBC (config/can/bench.dbc)
    backend: hardware             # hardware (python-can `interface`/`channel`) | replay (CAN log) | sim (bench_drivers)
    interface: socketcan          # any python-can interface: socketcan, pcan, kvaser, vector, virtual ...
    channel: can0
    bitrate: 0                    # 0 = leave the interface's bitrate as configured by the OS
    replay_path: ""               # python-can log (.asc/.blf/.log/.csv) for backend replay
    replay_realtime: true
    publish_rate_hz: 20.0         # /bench/operating_point, /bench/pressure, /bench/disc_temperature
    setpoint_period_s: 0.05       # setpoint frames are re-sent at this period (heartbeat)
    stale_cycles: 10.0            # an input is stale after this many of its DBC cycle times without a frame
    diagnostics_period_s: 1.0
    frame_id: brake_bench

# DAQ driver: microphone (B&K 4189) and accelerometer (B&K 4506) -> /bench/audio [Pa], /bench/vibration [m/s^2].
daq_driver:
  ros__parameters:
    backend: hardware             # hardware (sounddevice) | nidaqmx (NI-DAQmx) | replay (WAV/FLAC, MDF4) | sim
    sample_rate_hz: 20000.0       # thesis Dewe-43: 20 kHz; up to 51200
    chunk_duration_s: 0.05        # samples per SignalChunk = rate x this
    audio_sensitivity_v_per_pa: 0.050     # B&K 4189: 50 mV/Pa
    vibration_sensitivity_v_per_g: 0.100  # B&K 4506: 100 mV/g
    input_range_v: 10.0           # DAQ input range (+-V); |x| >= range is clipped
    stale_after_s: 1.0
    diagnostics_period_s: 1.0
    qos_depth: 100
    device: ""                    # sounddevice input device (name or index; "" = default)
    nidaqmx_device: Dev1          # nidaqmx: device whose ai0..aiN are the input_channels
    iepe_current_ma: 0.0          # nidaqmx: IEPE excitation (e.g. 4 mA for B&K 4189/4506) with AC coupling; 0 = off
    input_channels: [0, 1]        # device/file columns of the channels, in channel order ([-1] = in order)
    # N channels (docs/drivers.md): parallel lists, one entry per channel; [""] = the two channels above
    channel_names: [""]           # e.g. [mic_front, mic_rear, accel_caliper]
    channel_kinds: [""]           # microphone (-> /bench/audio) | accelerometer (/bench/vibration) | force | other
    channel_sensitivities: [0.0]  # V per channel unit, e.g. 0.050 (50 mV/Pa), 0.100 (100 mV/g)
    channel_units: [""]           # Pa | g or m/s^2 | N | any (other)
    channel_sim_gains_db: [0.0]   # simulated bench only: each sensor's level against the plant's reference
    volts_per_full_scale: 10.0    # hardware: volts at the DAQ input for a full-scale sample
    replay_path: ""               # 2-channel WAV/FLAC holding volts (audio, vibration)
    replay_realtime: true
    replay_volts_per_unit_sample: 1.0
    wait_for_subscribers_s: 0.0   # replay: wait up to this long for subscribers before the first chunk
    frame_id: brake_bench

# Squeal detector: STFT peaks (/bench/squeal/peaks) and SAE J2521 squeal events (/bench/squeal/events).
# The same settings drive `brake-bench analyze` (offline); see docs/detector.md.
squeal_detector:
  ros__parameters:
    window: hamming               # thesis section 5.2.2: Hamming, 70 % overlap
    window_length_s: 0.1          # 10 Hz bins; hop = (1 - overlap) x window = 30 ms
    overlap: 0.7
    f_min_hz: 200.0               # analysed band (peaks, overall levels); clipped to Nyquist
    f_max_hz: 20000.0
    squeal_f_min_hz: 1250.0       # SAE J2521 squeal band 1.25-16 kHz, clipped to Nyquist
    squeal_f_max_hz: 16000.0
    onset_level_dba: 70.0         # SAE J2521: a tone >= 70 dB(A) is a squeal
    hysteresis_db: 5.0            # an event lasts while its tone stays >= onset - this
    min_duration_s: 0.1
    max_gap_s: 0.1                # data gaps (dropped chunks) bridged inside one event
    vibration_onset_level_db: 40.0    # accelerometer tone event level [dB re vibration_reference_m_s2]
    vibration_reference_m_s2: 1.0     # 1.0: dB re 1 m/s^2; 1.0e-6: dB re 1 um/s^2 (ISO 1683)
    min_prominence_db: 10.0       # peak over the local background
    event_min_prominence_db: 15.0 # a tone must stand this far out to start an event
    max_peaks: 16                 # loudest peaks kept per frame
    background_block_hz: 320.0
    frequency_tolerance: 0.005    # a tone may move 0.5 % (or 2 bins) per frame and stay one event (drift)
    frequency_tolerance_bins: 2.0
    harmonic_max_order: 5
    harmonic_tolerance: 0.005
    confirm_tolerance: 0.005      # microphone and accelerometer tones agree within 0.5 %
    ongoing_period_s: 0.5         # ONGOING updates of an event at most this often
    publish_peaks: true
    idle_end_s: 2.0               # no samples for this long (wall time): open events are ended

# CEA predictor: looks the CEA table up at /bench/operating_point, serves /bench/cea/query (docs/cea.md).
cea_predictor:
  ros__parameters:
    table_path: ""                # CEA table file; "" = config/cea/tables/baseline.npz (brake-bench cea sweep)
    mu: .nan                      # friction coefficient of live predictions [-]; NaN = the table's default (0.4)
    publish_stale: false          # also predict for operating points flagged stale

# Foxglove bridge (optional, docs/live.md): the bench topics read-only over a WebSocket (foxglove-sdk), plus a rolling
# spectrogram, levels, operating point beside setpoints, CEA modes beside tones, controller. DDS stays on this PC.
bench_live_bridge:
  ros__parameters:
    host: "127.0.0.1"             # this PC only; the bench PC's LAN address (e.g. "192.168.10.2") for a viewing laptop
    port: 8765                    # Foxglove's default; 0 = any free port (logged)
    topics:                       # relayed as they are (CDR + ros2msg schema)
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
    spectrogram_topic: /bench/audio
    window_length_s: 0.1          # STFT window of the spectrogram (10 Hz bins) [s]
    hop_s: 0.05                   # one column every this much signal time [s]
    f_min_hz: 0.0                 # drawn band [Hz] (top clipped to Nyquist)
    f_max_hz: 10000.0
    db_min: 20.0                  # fixed colour scale [dB re 20 uPa]: the same on every view and every day
    db_max: 100.0
    history_s: 10.0               # time span of the rolling image [s]
    image_rows: 256               # image height [px]
    image_period_s: 0.5           # a new image every this much signal time [s]
    colormap: inferno             # inferno | viridis | magma | plasma | gray
    match_tolerance: 0.05         # CEA mode and detected tone paired within 5 % of the mode's frequency
    max_events: 10                # squeal events kept for the live tables
