<?xml version="1.0"?>
<package format="3">
  <name>uap_sim</name>
  <version>0.1.0</version>
  <description>Closed-loop simulation (non-reactive replay, outcome classification, metrics), perception limits (range, occlusion, noise), the scenario generator (IDM + MOBIL traffic with SAU/LAU/EU, witness ego, CommonRoad 2020a output) and the evaluation harness.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>uap_scenario</depend>
  <depend>uap_prediction</depend>
  <depend>uap_risk</depend>
  <depend>uap_sampling_planner</depend>
  <depend>uap_refiner</depend>
  <depend>pugixml</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json</depend>
  <depend>cairomm</depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
