<?xml version="1.0"?>
<package format="3">
  <name>uap_prediction</name>
  <version>0.1.0</version>
  <description>Predictors behind uap_core's Predictor interface: the constant-velocity baseline (CV) and the uncertainty-aware network (SAU, LAU, EU; LibTorch), its datasets, training and metrics.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>uap_scenario</depend>
  <depend>libtorch</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json</depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
