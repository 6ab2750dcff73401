# uap_sampling_planner: Frenet candidates, feasibility, tiers, cost (eq. 4), selection (Algorithm 2).
cmake_minimum_required(VERSION 3.22)
project(uap_sampling_planner VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

find_package(uap_core REQUIRED)
find_package(yaml-cpp REQUIRED)

# config.hpp takes a YAML::Node: yaml-cpp is a public dependency
uap_add_library(uap_sampling_planner
  SOURCES src/polynomial.cpp src/config.cpp src/feasibility.cpp src/cost.cpp src/candidates.cpp
          src/road_boundary.cpp src/sampling_planner.cpp
  PUBLIC uap_core::uap_core yaml-cpp)
uap_install_package(TARGETS uap_sampling_planner DEPENDENCIES uap_core yaml-cpp SHARE config)

uap_add_tests(TESTS test_polynomial test_config test_candidates test_feasibility test_cost test_road_boundary test_scenes
  LIBS uap_sampling_planner
  DEFINITIONS UAP_PLANNER_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config/sampling_planner.yaml")

uap_add_benchmark(bench_planner LIBS uap_sampling_planner INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/test)
