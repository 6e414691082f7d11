"""Test data of the application's tests: synthetic recordings and bags, and the simulated bench graph.

The ROS test helpers (probe node, nodes as processes, DDS isolation) are in brake_bench_ros.testing.
"""
