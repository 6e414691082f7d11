"""ROS 2 nodes of the cea_predictor package (thin layers over the pure core)."""
