"""ROS 2 nodes of the brake_bench_drivers package (thin layers over the pure core)."""
