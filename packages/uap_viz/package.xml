<?xml version="1.0"?>
<package format="3">
  <name>uap_viz</name>
  <version>0.1.0</version>
  <description>The one renderer (cairo): scene pictures (`uap render`), closed-loop frames and time series (`uap run --render`), and the case figures of experiment plans, all drawn with one view and one road painter.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>uap_scenario</depend>
  <depend>uap_sim</depend>
  <depend>cairomm</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
