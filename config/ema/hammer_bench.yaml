# The live ema mode on the simulated hammer: `brake-bench up --config config/ema/hammer_bench.yaml` from the
# repository root starts the DAQ driver playing config/ema/pad_hammer_test.yaml, the ema node (FRFs and coherence
# on /bench/ema/frf after every hit) and the recorder; then `brake-bench ema analyze recordings/<folder>
# --trigger-n 40 --record-s 0.45` analyses the recording. On the real bench: backend nidaqmx (or hardware) with the
# same channels. Strings are quoted: rcl reads a bare N as false.
brake_bench_up:
  ros__parameters:
    nodes:
      - "daq_driver=brake_bench_drivers.nodes.daq_driver"
      - "ema=modal_analysis.nodes.ema"
      - "bench_recorder=brake_bench.nodes.recorder"
    startup_timeout_s: 20.0
    shutdown_timeout_s: 10.0
    stop_first: [""]
    stop_last: ["daq_driver"]

daq_driver:
  ros__parameters:
    backend: "hammer"
    replay_path: "config/ema/pad_hammer_test.yaml"   # the hammer test file
    replay_realtime: true
    sample_rate_hz: 25600.0
    chunk_duration_s: 0.05
    input_range_v: 10.0
    channel_names: ["force@1+Z", "1+Z", "2+Z", "3+Z", "4+Z", "5+Z", "6+Z"]   # force@POINT: the driving point
    channel_kinds: ["force", "accelerometer", "accelerometer", "accelerometer", "accelerometer", "accelerometer", "accelerometer"]
    channel_sensitivities: [0.05, 0.0005, 0.0005, 0.0005, 0.0005, 0.0005, 0.0005]   # V/N (200 N range); V/(m/s^2)
    channel_units: ["N", "m/s^2", "m/s^2", "m/s^2", "m/s^2", "m/s^2", "m/s^2"]
    wait_for_subscribers_s: 20.0

ema:
  ros__parameters:
    force_channel: "force@1+Z"
    points: ["1+Z", "2+Z", "3+Z", "4+Z", "5+Z", "6+Z"]
    trigger_n: 40.0           # [N]
    record_s: 0.45            # record of a hit, and the least time between two [s]
    pretrigger_s: 0.005
    estimator: "H1"
    upper_hz: 10000.0         # FRFs published up to [Hz]

bench_recorder:
  ros__parameters:
    output: ""                # "" = recordings/bench_<date>_<time>
    topics:
      - "/bench/force=brake_bench_msgs/msg/SignalChunk"
      - "/bench/vibration=brake_bench_msgs/msg/SignalChunk"
      - "/bench/ema/frf=brake_bench_msgs/msg/FrfEstimate"
      - "/diagnostics=diagnostic_msgs/msg/DiagnosticArray"
    topic_prefixes: [""]
