# uap_refiner: Ipopt refinement of a planned trajectory (kinematic bicycle NLP, smooth risk term).
cmake_minimum_required(VERSION 3.22)
project(uap_refiner VERSION 0.1.0 LANGUAGES CXX)

include(CTest)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(uap_core REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(uap_refiner
  src/config.cpp
  src/problem.cpp
  src/nlp.cpp
  src/refiner.cpp
)
add_library(uap_refiner::uap_refiner ALIAS uap_refiner)
target_compile_options(uap_refiner PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_include_directories(uap_refiner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# nlp.hpp derives from Ipopt's TNLP and config.hpp takes a YAML::Node: both public
target_link_libraries(uap_refiner PUBLIC uap_core::uap_core yaml-cpp PkgConfig::IPOPT)
# src/refiner.cpp replaces Ipopt 3.11's getrusage-based CpuTime / SysTime: every executable that
# links the refiner exports these definitions, so that libipopt's calls bind to them
target_link_options(uap_refiner INTERFACE
  "LINKER:--export-dynamic-symbol=_ZN5Ipopt7CpuTimeEv"
  "LINKER:--export-dynamic-symbol=_ZN5Ipopt7SysTimeEv")

set(UAP_IPOPT_OPTIONS_FILE "${CMAKE_CURRENT_SOURCE_DIR}/../../third_party_configs/ipopt/ipopt.opt")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION share/uap_refiner/config)
install(TARGETS uap_refiner EXPORT uap_refinerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT uap_refinerTargets NAMESPACE uap_refiner::
  DESTINATION share/uap_refiner/cmake)
configure_package_config_file(cmake/uap_refinerConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uap_refinerConfig.cmake
  INSTALL_DESTINATION share/uap_refiner/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uap_refinerConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uap_refinerConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uap_refinerConfigVersion.cmake
  DESTINATION share/uap_refiner/cmake)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t test_nlp test_refiner test_config)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE uap_refiner GTest::gtest_main)
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
    target_compile_options(${t} PRIVATE -Wall -Wextra)
    target_compile_definitions(${t} PRIVATE
      UAP_REFINER_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config/refiner.yaml"
      UAP_IPOPT_OPTIONS="${UAP_IPOPT_OPTIONS_FILE}")
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_refiner bench/bench_refiner.cpp)
  target_link_libraries(bench_refiner PRIVATE uap_refiner benchmark::benchmark)
  target_include_directories(bench_refiner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_compile_definitions(bench_refiner PRIVATE UAP_IPOPT_OPTIONS="${UAP_IPOPT_OPTIONS_FILE}")
  install(TARGETS bench_refiner RUNTIME DESTINATION lib/uap_refiner)
  if(BUILD_TESTING)
    # benchmarks are kept compiling and run briefly; never a timed test
    add_test(NAME bench_refiner_smoke COMMAND bench_refiner --benchmark_min_time=0.001)
  endif()
endif()
