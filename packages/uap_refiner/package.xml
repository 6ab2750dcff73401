<?xml version="1.0"?>
<package format="3">
  <name>uap_refiner</name>
  <version>0.1.0</version>
  <description>Ipopt refinement of a planned trajectory: kinematic bicycle NLP over the planning horizon, warm-started from the sampling planner's selection, with a smooth Gaussian risk potential from the PredictionSet, road corridor and vehicle limits; exact Hessian.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <buildtool_depend>pkg-config</buildtool_depend>
  <depend>uap_core</depend>
  <depend>yaml-cpp</depend>
  <depend>coinor-libipopt-dev</depend>
  <test_depend>gtest</test_depend>
  <!-- test_problem only: the risk term's harm against uap_risk's model; the library never links it -->
  <test_depend>uap_risk</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
