<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>squeal_detector</name>
  <version>0.1.0</version>
  <description>Squeal detection: STFT peaks, SPL and dB(A), SAE J2521 squeal events, live node and offline analysis.</description>
  <maintainer email="nvh-bench@example.com">Brake bench developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>bench_config</exec_depend>
  <exec_depend>brake_bench_msgs</exec_depend>
  <exec_depend>brake_bench_ros</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-soundfile</exec_depend>
  <exec_depend>python3-asammdf</exec_depend>
  <exec_depend>python3-jinja2</exec_depend>
  <exec_depend>python3-markdown-it</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
