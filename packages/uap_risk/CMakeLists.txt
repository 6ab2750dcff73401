# uap_risk: collision probability, harm, every uncertainty-aware risk model, preliminary checks.
cmake_minimum_required(VERSION 3.22)
project(uap_risk VERSION 0.1.0 LANGUAGES CXX)

include(CTest)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(uap_core REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(uap_risk
  src/bivariate_normal.cpp
  src/plackett_kernel.cpp
  src/collision_probability.cpp
  src/harm.cpp
  src/calibration.cpp
  src/parameters.cpp
  src/risk_models.cpp
  src/risk_case.cpp
)
add_library(uap_risk::uap_risk ALIAS uap_risk)
target_compile_options(uap_risk PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_include_directories(uap_risk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# nlohmann-json is public (risk_case.hpp takes and returns json); yaml-cpp stays private.
target_link_libraries(uap_risk PUBLIC uap_core::uap_core nlohmann_json::nlohmann_json PRIVATE yaml-cpp)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS uap_risk EXPORT uap_riskTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT uap_riskTargets NAMESPACE uap_risk:: DESTINATION share/uap_risk/cmake)
configure_package_config_file(cmake/uap_riskConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uap_riskConfig.cmake
  INSTALL_DESTINATION share/uap_risk/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uap_riskConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uap_riskConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uap_riskConfigVersion.cmake
  DESTINATION share/uap_risk/cmake)
install(DIRECTORY config/ DESTINATION share/uap_risk/config)
install(DIRECTORY examples/ DESTINATION share/uap_risk/examples)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t test_bivariate_normal test_collision_probability test_harm test_calibration test_parameters
            test_risk_models test_risk_case)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE uap_risk GTest::gtest_main)
    target_compile_options(${t} PRIVATE -Wall -Wextra)
    target_compile_definitions(${t} PRIVATE
      UAP_RISK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_risk bench/bench_risk.cpp)
  target_link_libraries(bench_risk PRIVATE uap_risk benchmark::benchmark)
  install(TARGETS bench_risk RUNTIME DESTINATION lib/uap_risk)
  if(BUILD_TESTING)
    # benchmarks are kept compiling and run briefly; never a timed test
    add_test(NAME bench_risk_smoke COMMAND bench_risk --benchmark_min_time=0.001)
  endif()
endif()
