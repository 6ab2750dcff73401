<?xml version="1.0"?>
<package format="3">
  <name>uap_risk</name>
  <version>0.1.0</version>
  <description>UAP risk: collision probability (exact rectangle masses with Genz's bivariate normal), harm, every uncertainty-aware risk model of the paper (SAU, LAU wR/mlR/maxR, EU calib/calib_sau/eu_only/avgR/maxR, comprehensive) and Algorithm 2's preliminary collision checks.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json</depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
