<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>bench_live</name>
  <version>0.1.0</version>
  <description>Live view of the bench: a read-only Foxglove WebSocket bridge with a rolling spectrogram, and the terminal monitor's screen.</description>
  <maintainer email="nvh-bench@example.com">Brake bench developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>bench_config</exec_depend>
  <exec_depend>brake_bench_msgs</exec_depend>
  <exec_depend>brake_bench_ros</exec_depend>
  <exec_depend>brake_bench</exec_depend>
  <exec_depend>squeal_detector</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-rich</exec_depend>
  <exec_depend>python3-rosbags</exec_depend>
  <!-- foxglove-sdk (PyPI, pinned in requirements.txt): no rosdep key -->
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-websockets</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
