"""ROS 2 nodes of modal_analysis (thin layers over the ROS-free core)."""
