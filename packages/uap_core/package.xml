<?xml version="1.0"?>
<package format="3">
  <name>uap_core</name>
  <version>0.1.0</version>
  <description>UAP core: shared data contracts (State, Trajectory, OrientedBox, PredictionSet, RiskModel, TrajectoryPlanner), occupancy polygons (CGAL), collision queries (FCL) and the Frenet reference path.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>eigen</depend>
  <depend>cgal</depend>
  <depend>fcl</depend>
  <test_depend>gtest</test_depend>
  <test_depend>yaml-cpp</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
