<?xml version="1.0"?>
<package format="3">
  <name>uap_scenario</name>
  <version>0.1.0</version>
  <description>CommonRoad scenario model, XML reader (2017a-2020a) and writer (2020a) with pugixml, lanelet routing, drivable area and goal check.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>pugixml</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
