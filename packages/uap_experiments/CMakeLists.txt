# uap_experiments: evaluation over suites (worker processes, shards), metrics and their intervals,
# experiment plans (the paper's Tables 1-7), tables, case figures, run logs, Slurm job scripts.
cmake_minimum_required(VERSION 3.22)
project(uap_experiments VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

find_package(uap_core REQUIRED)
find_package(uap_scenario REQUIRED)
find_package(uap_prediction REQUIRED)
find_package(uap_generator REQUIRED)
find_package(uap_sim REQUIRED)
find_package(uap_viz REQUIRED)
find_package(pugixml REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

uap_add_library(uap_experiments
  SOURCES src/metrics.cpp src/evaluation.cpp src/plan.cpp src/tables.cpp src/runner.cpp src/cases.cpp src/run_log.cpp src/slurm.cpp
  PUBLIC uap_sim::uap_sim uap_generator::uap_generator uap_prediction::uap_prediction uap_scenario::uap_scenario
         uap_core::uap_core nlohmann_json::nlohmann_json
  PRIVATE uap_viz::uap_viz pugixml::pugixml yaml-cpp)
uap_install_package(TARGETS uap_experiments
  DEPENDENCIES uap_core uap_scenario uap_prediction uap_generator uap_sim uap_viz nlohmann_json pugixml yaml-cpp)

uap_add_tests(TESTS test_metrics test_experiments test_every_method test_methods test_slurm LIBS uap_experiments
  DEFINITIONS UAP_REPO_ROOT="${UAP_REPO_ROOT}" TIMEOUT 600)
