# uap_prediction: predictors producing uap_core::PredictionSet: the constant-velocity baseline and the
# uncertainty-aware network (LibTorch, kept out of public headers), datasets, training, metrics.
cmake_minimum_required(VERSION 3.22)
project(uap_prediction VERSION 0.1.0 LANGUAGES CXX)

include(CTest)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(uap_core REQUIRED)
find_package(uap_scenario REQUIRED)
find_package(Torch REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(uap_prediction
  src/constant_velocity.cpp
  src/features.cpp
  src/dataset.cpp
  src/model_config.cpp
  src/network.cpp
  src/training.cpp
  src/network_predictor.cpp
  src/metrics.cpp
)
add_library(uap_prediction::uap_prediction ALIAS uap_prediction)
target_compile_options(uap_prediction PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_include_directories(uap_prediction PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(uap_prediction PUBLIC uap_core::uap_core uap_scenario::uap_scenario
  PRIVATE ${TORCH_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS uap_prediction EXPORT uap_predictionTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT uap_predictionTargets NAMESPACE uap_prediction:: DESTINATION share/uap_prediction/cmake)
configure_package_config_file(cmake/uap_predictionConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uap_predictionConfig.cmake
  INSTALL_DESTINATION share/uap_prediction/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uap_predictionConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uap_predictionConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uap_predictionConfigVersion.cmake
  DESTINATION share/uap_prediction/cmake)

install(DIRECTORY config/ DESTINATION share/uap_prediction/config)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(test_constant_velocity test/test_constant_velocity.cpp)
  target_link_libraries(test_constant_velocity PRIVATE uap_prediction GTest::gtest_main)
  gtest_discover_tests(test_constant_velocity DISCOVERY_TIMEOUT 60)
  foreach(t test_features test_metrics)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE uap_prediction GTest::gtest_main)
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
  # Uses the internal LibTorch header (src/network_impl.hpp) for the loss tests.
  add_executable(test_network test/test_network.cpp)
  target_include_directories(test_network PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(test_network PRIVATE uap_prediction ${TORCH_LIBRARIES} GTest::gtest_main)
  gtest_discover_tests(test_network DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_network_predictor bench/bench_network_predictor.cpp)
  target_link_libraries(bench_network_predictor PRIVATE uap_prediction benchmark::benchmark)
  target_compile_definitions(bench_network_predictor PRIVATE
    UAP_PREDICTION_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  install(TARGETS bench_network_predictor RUNTIME DESTINATION lib/uap_prediction)
  if(BUILD_TESTING)
    add_test(NAME bench_network_predictor_smoke COMMAND bench_network_predictor --benchmark_min_time=0.001)
  endif()
endif()
