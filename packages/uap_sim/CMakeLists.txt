# uap_sim: the closed loop, perception limits, the oracle, the prediction memo and the method
# registry (the composition root of predictors, risk models and planners; the refined planner).
cmake_minimum_required(VERSION 3.22)
project(uap_sim VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

find_package(uap_core REQUIRED)
find_package(uap_scenario REQUIRED)
find_package(uap_prediction REQUIRED)
find_package(uap_risk REQUIRED)
find_package(uap_sampling_planner REQUIRED)
find_package(uap_refiner REQUIRED)
find_package(uap_generator REQUIRED)
find_package(yaml-cpp REQUIRED)

uap_add_library(uap_sim
  SOURCES src/perception.cpp src/simulator.cpp src/replay_planner.cpp src/methods.cpp src/config_paths.cpp
          src/oracle.cpp src/refined_planner.cpp src/prediction_memo.cpp
  PUBLIC uap_scenario::uap_scenario uap_core::uap_core uap_prediction::uap_prediction
         uap_sampling_planner::uap_sampling_planner uap_refiner::uap_refiner uap_generator::uap_generator
  PRIVATE uap_risk::uap_risk yaml-cpp)
# Where the default configs are found at run time: installed share folder first, then the source tree.
target_compile_definitions(uap_sim PRIVATE
  UAP_SIM_INSTALL_SHARE="${CMAKE_INSTALL_PREFIX}/share/uap_sim"
  UAP_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  UAP_REPO_ROOT="${UAP_REPO_ROOT}")
uap_install_package(TARGETS uap_sim
  DEPENDENCIES uap_core uap_scenario uap_prediction uap_risk uap_sampling_planner uap_refiner uap_generator yaml-cpp
  SHARE config)

uap_add_tests(TESTS test_simulator test_perception test_witness test_methods LIBS uap_sim
  DEFINITIONS UAP_REPO_ROOT="${UAP_REPO_ROOT}" TIMEOUT 600)

uap_add_benchmark(bench_sim LIBS uap_sim)
uap_add_benchmark(bench_cycle LIBS uap_risk::uap_risk uap_sampling_planner::uap_sampling_planner)
uap_add_benchmark(bench_full_cycle LIBS uap_sim uap_prediction::uap_prediction)
