<?xml version="1.0"?>
<package format="3">
  <name>uap_cmake</name>
  <version>0.1.0</version>
  <description>The project's CMake helpers: compile options, library / install / config-file boilerplate, test and benchmark registration, found by every package with find_package(uap_cmake).</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
