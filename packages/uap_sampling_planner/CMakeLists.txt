# uap_sampling_planner: Frenet candidates, feasibility, tiers, cost (eq. 4), selection (Algorithm 2).
cmake_minimum_required(VERSION 3.22)
project(uap_sampling_planner VERSION 0.1.0 LANGUAGES CXX)

include(CTest)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(uap_core REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(uap_sampling_planner
  src/polynomial.cpp
  src/config.cpp
  src/feasibility.cpp
  src/cost.cpp
  src/candidates.cpp
  src/road_boundary.cpp
  src/sampling_planner.cpp
)
add_library(uap_sampling_planner::uap_sampling_planner ALIAS uap_sampling_planner)
target_compile_options(uap_sampling_planner PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_include_directories(uap_sampling_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(uap_sampling_planner PUBLIC uap_core::uap_core yaml-cpp)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION share/uap_sampling_planner/config)
install(TARGETS uap_sampling_planner EXPORT uap_sampling_plannerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT uap_sampling_plannerTargets NAMESPACE uap_sampling_planner::
  DESTINATION share/uap_sampling_planner/cmake)
configure_package_config_file(cmake/uap_sampling_plannerConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uap_sampling_plannerConfig.cmake
  INSTALL_DESTINATION share/uap_sampling_planner/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uap_sampling_plannerConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uap_sampling_plannerConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uap_sampling_plannerConfigVersion.cmake
  DESTINATION share/uap_sampling_planner/cmake)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t test_polynomial test_config test_candidates test_feasibility test_cost test_road_boundary test_scenes)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE uap_sampling_planner GTest::gtest_main)
    target_compile_options(${t} PRIVATE -Wall -Wextra)
    target_compile_definitions(${t} PRIVATE
      UAP_PLANNER_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config/sampling_planner.yaml")
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_planner bench/bench_planner.cpp)
  target_link_libraries(bench_planner PRIVATE uap_sampling_planner benchmark::benchmark)
  target_include_directories(bench_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  install(TARGETS bench_planner RUNTIME DESTINATION lib/uap_sampling_planner)
  if(BUILD_TESTING)
    # benchmarks are kept compiling and run briefly; never a timed test
    add_test(NAME bench_planner_smoke COMMAND bench_planner --benchmark_min_time=0.001)
  endif()
endif()
