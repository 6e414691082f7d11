<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>bench_config</name>
  <version>0.1.0</version>
  <description>What every bench package shares, ROS-free: where config/ lives, the config file formats, units and physical constants, the error base.</description>
  <maintainer email="nvh-bench@example.com">Brake bench developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-yaml</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
