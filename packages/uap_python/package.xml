<?xml version="1.0"?>
<package format="3">
  <name>uap_python</name>
  <version>0.1.0</version>
  <description>Python bindings (pybind11): read CommonRoad scenarios into numpy arrays, evaluate risk cases, run the closed loop and plan one cycle with any method of the registry, from `import uap`.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>uap_scenario</depend>
  <depend>uap_risk</depend>
  <depend>uap_sim</depend>
  <depend>uap_experiments</depend>
  <depend>pybind11-dev</depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>uap_tools</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
