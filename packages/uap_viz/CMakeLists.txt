# uap_viz: the one renderer (cairo) for scenes, closed-loop frames and time series, and case figures.
cmake_minimum_required(VERSION 3.22)
project(uap_viz VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

find_package(uap_core REQUIRED)
find_package(uap_scenario REQUIRED)
find_package(uap_sim REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIROMM REQUIRED IMPORTED_TARGET cairomm-1.16)

uap_add_library(uap_viz
  SOURCES src/view.cpp src/scene_render.cpp src/run_render.cpp
  PUBLIC uap_sim::uap_sim uap_scenario::uap_scenario uap_core::uap_core
  PRIVATE PkgConfig::CAIROMM)
uap_install_package(TARGETS uap_viz
  DEPENDENCIES uap_core uap_scenario uap_sim
  CONFIG_EXTRA "find_dependency(PkgConfig)\npkg_check_modules(CAIROMM REQUIRED IMPORTED_TARGET cairomm-1.16)\n")

uap_add_tests(TESTS test_viz LIBS uap_viz PkgConfig::CAIROMM
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/src DEFINITIONS UAP_REPO_ROOT="${UAP_REPO_ROOT}")
