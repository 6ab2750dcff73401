# uap_prediction: predictors producing uap_core::PredictionSet (today the constant-velocity baseline).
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

add_library(uap_prediction src/constant_velocity.cpp)
add_library(uap_prediction::uap_prediction ALIAS uap_prediction)
target_compile_options(uap_prediction PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_include_directories(uap_prediction PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(uap_prediction PUBLIC uap_core::uap_core)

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

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(test_constant_velocity test/test_constant_velocity.cpp)
  target_link_libraries(test_constant_velocity PRIVATE uap_prediction GTest::gtest_main)
  gtest_discover_tests(test_constant_velocity DISCOVERY_TIMEOUT 60)
endif()
