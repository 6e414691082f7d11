<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>modal_analysis</name>
  <version>0.1.0</version>
  <description>Experimental modal analysis from impact-hammer tests (FRF estimation, LSCF poles, mode shapes, MAC), ROS-free core.</description>
  <maintainer email="nvh-bench@example.com">Brake bench developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>bench_config</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>brake_bench_msgs</exec_depend>
  <exec_depend>brake_bench_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
