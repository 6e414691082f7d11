"""Thin rclpy layers of the live view: the Foxglove bridge node and the monitor's watcher."""
