# uap_generator: roads, IDM + MOBIL traffic with the three uncertainties, the witness ego, scenario
# and solution files (`uap generate`).
cmake_minimum_required(VERSION 3.22)
project(uap_generator VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

find_package(uap_core REQUIRED)
find_package(uap_scenario REQUIRED)
find_package(pugixml REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

uap_add_library(uap_generator
  SOURCES src/road.cpp src/traffic.cpp src/traffic_state.cpp src/idm_mobil.cpp src/junction.cpp
    src/rare_behaviours.cpp src/traffic_placement.cpp src/generator.cpp src/solution.cpp
  PUBLIC uap_scenario::uap_scenario uap_core::uap_core
  PRIVATE pugixml::pugixml yaml-cpp nlohmann_json::nlohmann_json)
uap_install_package(TARGETS uap_generator
  DEPENDENCIES uap_core uap_scenario pugixml yaml-cpp nlohmann_json
  SHARE config)

uap_add_tests(TESTS test_generator test_solution LIBS uap_generator
  DEFINITIONS UAP_GENERATOR_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" TIMEOUT 600)
