# uap_tools: the `uap` command line.
cmake_minimum_required(VERSION 3.22)
project(uap_tools VERSION 0.1.0 LANGUAGES CXX)

include(CTest)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(uap_core REQUIRED)
find_package(uap_scenario REQUIRED)
find_package(uap_sim REQUIRED)
find_package(uap_risk REQUIRED)
find_package(uap_dds REQUIRED)
find_package(uap_prediction REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIROMM REQUIRED IMPORTED_TARGET cairomm-1.16)

# The commands as a library, so tests call them in-process as well as through the binary.
add_library(uap_cli STATIC
  src/cmd_scenario.cpp
  src/cmd_sim.cpp
  src/cmd_risk.cpp
  src/cmd_dds.cpp
  src/cmd_prediction.cpp
  src/info.cpp
  src/render.cpp
  src/samples.cpp
)
target_include_directories(uap_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(uap_cli PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(uap_cli PUBLIC uap_dds::uap_dds uap_sim::uap_sim uap_prediction::uap_prediction uap_risk::uap_risk uap_scenario::uap_scenario uap_core::uap_core
  nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE PkgConfig::CAIROMM yaml-cpp)

add_executable(uap src/main.cpp)
target_compile_options(uap PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
target_link_libraries(uap PRIVATE uap_cli CLI11::CLI11)
install(TARGETS uap RUNTIME DESTINATION bin)

add_executable(uap_write_samples src/write_samples_main.cpp)
target_link_libraries(uap_write_samples PRIVATE uap_cli CLI11::CLI11)
install(TARGETS uap_write_samples RUNTIME DESTINATION bin)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  get_filename_component(UAP_REPO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
  foreach(t test_cli test_samples test_sim_cli test_risk_cli test_prediction_cli test_dds_cli test_experiments_cli)
    add_executable(${t} test/${t}.cpp)
    target_link_libraries(${t} PRIVATE uap_cli GTest::gtest_main)
    target_compile_definitions(${t} PRIVATE
      UAP_BINARY="$<TARGET_FILE:uap>"
      UAP_REPO_ROOT="${UAP_REPO_ROOT}"
      UAP_SHARED_SCENARIOS="${UAP_REPO_ROOT}/../shared/scenarios/commonroad")
    add_dependencies(${t} uap)
    gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60)
  endforeach()
endif()
