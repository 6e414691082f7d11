<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>brake_bench_drivers</name>
  <version>0.1.0</version>
  <description>Driver nodes of the brake bench (CAN pressure/speed/temperature, DAQ audio/vibration) with hardware, file replay and simulated-bench backends.</description>
  <maintainer email="nvh-bench@example.com">Brake bench developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>bench_config</exec_depend>
  <exec_depend>brake_bench_msgs</exec_depend>
  <exec_depend>brake_bench_ros</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>cea_predictor</exec_depend>
  <exec_depend>modal_analysis</exec_depend>  <!-- simulated hammer test: modal synthesis -->
  <exec_depend>squeal_detector</exec_depend>  <!-- MDF4 replay: the one MDF4 reader -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-can</exec_depend>
  <exec_depend>python3-cantools</exec_depend>
  <exec_depend>python3-soundfile</exec_depend>
  <exec_depend>python3-sounddevice</exec_depend>
  <exec_depend>python3-nidaqmx</exec_depend>
  <exec_depend>python3-asammdf</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
