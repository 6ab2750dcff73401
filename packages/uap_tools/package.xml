<?xml version="1.0"?>
<package format="3">
  <name>uap_tools</name>
  <version>0.1.0</version>
  <description>The `uap` command line: scenario info and rendering (and, as later packages land, simulation, evaluation, training and experiments).</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>uap_scenario</depend>
  <depend>uap_generator</depend>
  <depend>uap_sim</depend>
  <depend>uap_experiments</depend>
  <depend>uap_viz</depend>
  <depend>uap_risk</depend>
  <depend>uap_dds</depend>
  <depend>uap_prediction</depend>
  <depend>yaml-cpp</depend>
  <depend>cli11</depend>
  <depend>nlohmann-json</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
