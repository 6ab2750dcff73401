# uap_scenario: CommonRoad model, XML read/write (pugixml), routing, drivable area, goal check.
cmake_minimum_required(VERSION 3.22)
project(uap_scenario VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

find_package(uap_core REQUIRED)
find_package(pugixml REQUIRED)

uap_add_library(uap_scenario
  SOURCES src/model.cpp src/reader.cpp src/writer.cpp src/routing.cpp src/goal.cpp src/planar.cpp
  PUBLIC uap_core::uap_core
  PRIVATE pugixml::pugixml)
# a static uap_scenario links pugixml privately: consumers still need the target
uap_install_package(TARGETS uap_scenario DEPENDENCIES uap_core pugixml SHARE config)

# Where the shared real CommonRoad scenarios are (tests skip what needs them when absent).
set(UAP_SHARED_SCENARIOS "${UAP_REPO_ROOT}/../shared/scenarios/commonroad" CACHE PATH
  "folder of the shared real CommonRoad scenarios")
uap_add_tests(TESTS test_reader test_writer test_routing test_goal test_bad_input test_shared_scenarios
  LIBS uap_scenario
  DEFINITIONS UAP_SHARED_SCENARIOS="${UAP_SHARED_SCENARIOS}" UAP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
# the writer test checks the output's structure with an XML parser
if(BUILD_TESTING)
  target_link_libraries(test_writer PRIVATE pugixml::pugixml)
endif()

uap_add_benchmark(bench_scenario LIBS uap_scenario DEFINITIONS UAP_SHARED_SCENARIOS="${UAP_SHARED_SCENARIOS}")
