"""ROS 2 nodes of the squeal_detector package (thin layers over the pure core)."""
