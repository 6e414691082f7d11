<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>brake_bench</name>
  <version>0.1.0</version>
  <description>Bench controller, rosbag2 recorder and playback, bring-up, the brake-bench command line and reports.</description>
  <maintainer email="nvh-bench@example.com">Brake bench developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>bench_config</exec_depend>
  <exec_depend>brake_bench_msgs</exec_depend>
  <exec_depend>brake_bench_ros</exec_depend>
  <exec_depend>brake_bench_drivers</exec_depend>
  <exec_depend>squeal_detector</exec_depend>
  <exec_depend>cea_predictor</exec_depend>
  <exec_depend>gap_diagnosis</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-rosbags</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
