"""ROS 2 nodes of the brake_bench package (thin layers over the pure cores)."""
