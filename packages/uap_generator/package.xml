<?xml version="1.0"?>
<package format="3">
  <name>uap_generator</name>
  <version>0.1.0</version>
  <description>The scenario generator: highways, merges, 4-way intersections and T-junctions with IDM + MOBIL traffic carrying SAU / LAU / EU, a witness ego whose trajectory becomes the solution file, CommonRoad 2020a output, datasets with a 3:1:1 split.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>uap_scenario</depend>
  <depend>pugixml</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
