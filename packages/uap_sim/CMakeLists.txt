# uap_sim: closed loop, perception limits, metrics, scenario generator, evaluation harness.
cmake_minimum_required(VERSION 3.22)
project(uap_sim VERSION 0.1.0 LANGUAGES CXX)

include(CTest)  # before any find_package that might turn BUILD_TESTING off
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(uap_core REQUIRED)
find_package(uap_scenario REQUIRED)
find_package(uap_prediction REQUIRED)
find_package(uap_risk REQUIRED)
find_package(uap_sampling_planner REQUIRED)
find_package(uap_refiner REQUIRED)
find_package(pugixml REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIROMM REQUIRED IMPORTED_TARGET cairomm-1.16)

get_filename_component(UAP_REPO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
include(GNUInstallDirs)

add_library(uap_sim
  src/solution.cpp
  src/perception.cpp
  src/simulator.cpp
  src/replay_planner.cpp
  src/methods.cpp
  src/metrics.cpp
  src/evaluation.cpp
  src/road.cpp
  src/traffic.cpp
  src/generator.cpp
  src/render.cpp
  src/config_paths.cpp
  src/oracle.cpp
  src/refined_planner.cpp
  src/run_log.cpp
  src/experiments.cpp
  src/cases.cpp
  src/prediction_memo.cpp
)
add_library(uap_sim::uap_sim ALIAS uap_sim)
target_compile_options(uap_sim PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_include_directories(uap_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Where the default configs are found at run time: installed share folder first, then the source tree.
target_compile_definitions(uap_sim PRIVATE
  UAP_SIM_INSTALL_SHARE="${CMAKE_INSTALL_PREFIX}/share/uap_sim"
  UAP_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  UAP_REPO_ROOT="${UAP_REPO_ROOT}")
target_link_libraries(uap_sim
  PUBLIC uap_scenario::uap_scenario uap_core::uap_core uap_prediction::uap_prediction
  PUBLIC uap_sampling_planner::uap_sampling_planner uap_refiner::uap_refiner
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE uap_risk::uap_risk
  PRIVATE pugixml::pugixml yaml-cpp PkgConfig::CAIROMM)

include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION share/uap_sim/config)
install(TARGETS uap_sim EXPORT uap_simTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT uap_simTargets NAMESPACE uap_sim:: DESTINATION share/uap_sim/cmake)
configure_package_config_file(cmake/uap_simConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uap_simConfig.cmake
  INSTALL_DESTINATION share/uap_sim/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uap_simConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uap_simConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uap_simConfigVersion.cmake
  DESTINATION share/uap_sim/cmake)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t test_simulator test_perception test_generator test_metrics test_solution test_methods test_experiments test_every_method)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE uap_sim GTest::gtest_main)
    target_compile_options(${t} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
    target_compile_definitions(${t} PRIVATE UAP_REPO_ROOT="${UAP_REPO_ROOT}")
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_sim bench/bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE uap_sim benchmark::benchmark)
  add_executable(bench_cycle bench/bench_cycle.cpp)
  target_link_libraries(bench_cycle PRIVATE uap_risk::uap_risk uap_sampling_planner::uap_sampling_planner benchmark::benchmark)
  install(TARGETS bench_sim bench_cycle RUNTIME DESTINATION lib/uap_sim)
  if(BUILD_TESTING)
    add_test(NAME bench_sim_smoke COMMAND bench_sim --benchmark_min_time=0.001)
    add_test(NAME bench_cycle_smoke COMMAND bench_cycle --benchmark_min_time=0.001)
  endif()
endif()
