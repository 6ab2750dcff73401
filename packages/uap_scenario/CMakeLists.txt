# uap_scenario: CommonRoad model, XML read/write (pugixml), routing, drivable area, goal check.
cmake_minimum_required(VERSION 3.22)
project(uap_scenario VERSION 0.1.0 LANGUAGES CXX)

include(CTest)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(uap_core REQUIRED)
find_package(pugixml REQUIRED)

add_library(uap_scenario
  src/model.cpp
  src/reader.cpp
  src/writer.cpp
  src/routing.cpp
  src/goal.cpp
  src/planar.cpp
)
add_library(uap_scenario::uap_scenario ALIAS uap_scenario)
target_compile_options(uap_scenario PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_include_directories(uap_scenario PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(uap_scenario PUBLIC uap_core::uap_core PRIVATE pugixml::pugixml)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION share/uap_scenario/config)
install(TARGETS uap_scenario EXPORT uap_scenarioTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT uap_scenarioTargets NAMESPACE uap_scenario:: DESTINATION share/uap_scenario/cmake)
configure_package_config_file(cmake/uap_scenarioConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uap_scenarioConfig.cmake
  INSTALL_DESTINATION share/uap_scenario/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uap_scenarioConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uap_scenarioConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uap_scenarioConfigVersion.cmake
  DESTINATION share/uap_scenario/cmake)

# Where the shared real CommonRoad scenarios are (tests skip what needs them when absent).
get_filename_component(UAP_REPO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(UAP_SHARED_SCENARIOS "${UAP_REPO_ROOT}/../shared/scenarios/commonroad" CACHE PATH
  "folder of the shared real CommonRoad scenarios")

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t test_reader test_writer test_routing test_goal test_bad_input test_shared_scenarios)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE uap_scenario GTest::gtest_main)
    target_compile_definitions(${t} PRIVATE
      UAP_SHARED_SCENARIOS="${UAP_SHARED_SCENARIOS}"
      UAP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
  # the writer test checks the output's structure with an XML parser
  target_link_libraries(test_writer PRIVATE pugixml::pugixml)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_scenario bench/bench_scenario.cpp)
  target_link_libraries(bench_scenario PRIVATE uap_scenario benchmark::benchmark)
  target_compile_definitions(bench_scenario PRIVATE UAP_SHARED_SCENARIOS="${UAP_SHARED_SCENARIOS}")
  install(TARGETS bench_scenario RUNTIME DESTINATION lib/uap_scenario)
  if(BUILD_TESTING)
    add_test(NAME bench_scenario_smoke COMMAND bench_scenario --benchmark_min_time=0.001)
  endif()
endif()
