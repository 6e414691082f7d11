<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>cea_predictor</name>
  <version>0.1.0</version>
  <description>Reduced-order complex eigenvalue analysis of the brake, CEA tables, Abaqus import and the predictor node.</description>
  <maintainer email="nvh-bench@example.com">Brake bench developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>bench_config</exec_depend>
  <exec_depend>brake_bench_msgs</exec_depend>
  <exec_depend>brake_bench_ros</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
