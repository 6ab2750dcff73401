<?xml version="1.0"?>
<package format="3">
  <name>uap_experiments</name>
  <version>0.1.0</version>
  <description>Evaluation over scenario suites (worker processes, deterministic shards, progress), per-run results and their summaries (SR / CR / AS with intervals), experiment plans reproducing the paper's Tables 1-7, tables, case figures and run logs.</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>uap_scenario</depend>
  <depend>uap_prediction</depend>
  <depend>uap_generator</depend>
  <depend>uap_sim</depend>
  <depend>uap_viz</depend>
  <depend>pugixml</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
