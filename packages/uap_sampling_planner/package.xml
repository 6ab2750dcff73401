<?xml version="1.0"?>
<package format="3">
  <name>uap_sampling_planner</name>
  <version>0.1.0</version>
  <description>Frenet-lattice sampling planner (paper Algorithm 2): 225 primary + 16 emergency candidates, feasibility / road-boundary / preliminary collision checks into tiers, cost of eq. 4, tiered selection.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
