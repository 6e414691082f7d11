<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>gap_diagnosis</name>
  <version>0.1.0</version>
  <description>The sim-to-real gap diagnosis: where the CEA and the bench disagree, which unmodelled effect causes it, and how far the gap shrinks once that effect is added, checked on held-out runs.</description>
  <maintainer email="nvh-bench@example.com">Brake bench developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>bench_config</exec_depend>
  <exec_depend>cea_predictor</exec_depend>
  <exec_depend>squeal_detector</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
