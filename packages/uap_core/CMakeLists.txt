# uap_core: contracts, occupancy (CGAL), collision (FCL), Frenet reference path.
cmake_minimum_required(VERSION 3.22)
project(uap_core VERSION 0.1.0 LANGUAGES CXX)

include(CTest)  # before find_package(CGAL), which otherwise turns BUILD_TESTING off
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(fcl 0.7 REQUIRED)

add_library(uap_core
  src/geometry.cpp
  src/occupancy.cpp
  src/collision.cpp
  src/reference_path.cpp
  src/contracts.cpp
  src/atomic_file.cpp
  src/goal.cpp
)
add_library(uap_core::uap_core ALIAS uap_core)
target_compile_options(uap_core PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_include_directories(uap_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# CGAL and FCL stay private: no public header includes them (compile cost, see TOOLCHAIN).
target_link_libraries(uap_core PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL fcl)
# CGAL's -frounding-math (needed by its interval filters) costs ~20% on the Frenet hot path;
# only occupancy.cpp uses CGAL, so the other sources opt out.
set_source_files_properties(src/geometry.cpp src/collision.cpp src/reference_path.cpp src/contracts.cpp src/atomic_file.cpp src/goal.cpp
  PROPERTIES COMPILE_OPTIONS -fno-rounding-math)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS uap_core EXPORT uap_coreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT uap_coreTargets NAMESPACE uap_core:: DESTINATION share/uap_core/cmake)
configure_package_config_file(cmake/uap_coreConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uap_coreConfig.cmake
  INSTALL_DESTINATION share/uap_core/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uap_coreConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uap_coreConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uap_coreConfigVersion.cmake
  DESTINATION share/uap_core/cmake)
install(DIRECTORY config/ DESTINATION share/uap_core/config)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t test_geometry test_occupancy test_collision test_reference_path test_contracts test_atomic_file test_goal)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE uap_core GTest::gtest_main)
    target_compile_options(${t} PRIVATE -Wall -Wextra)
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
  # the CGAL-vs-FCL agreement test needs CGAL directly
  target_link_libraries(test_collision PRIVATE CGAL::CGAL)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_core bench/bench_core.cpp)
  target_link_libraries(bench_core PRIVATE uap_core benchmark::benchmark)
  install(TARGETS bench_core RUNTIME DESTINATION lib/uap_core)
  if(BUILD_TESTING)
    # benchmarks are kept compiling and run briefly; never a timed test
    add_test(NAME bench_core_smoke COMMAND bench_core --benchmark_min_time=0.001)
  endif()
endif()
