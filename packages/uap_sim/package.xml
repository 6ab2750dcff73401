<?xml version="1.0"?>
<package format="3">
  <name>uap_sim</name>
  <version>0.1.0</version>
  <description>The closed loop (non-reactive replay, outcome classification), perception limits (range, occlusion, noise), the oracle predictor, the prediction memo and the method registry: the composition root of predictors, risk models and planners (the refined planner, the witness replay).</description>
  <maintainer email="dev@uap.invalid">UAP developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>uap_cmake</buildtool_depend>
  <depend>uap_core</depend>
  <depend>uap_scenario</depend>
  <depend>uap_prediction</depend>
  <depend>uap_risk</depend>
  <depend>uap_sampling_planner</depend>
  <depend>uap_refiner</depend>
  <depend>uap_generator</depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
