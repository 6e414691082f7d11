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
