# uap_refiner: the Ipopt NLP that refines a sampled trajectory (kinematic bicycle, corridor, comfort,
# smooth risk terms), with fallbacks.
cmake_minimum_required(VERSION 3.22)
project(uap_refiner VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

find_package(uap_core REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# nlp.hpp derives from Ipopt's TNLP and config.hpp takes a YAML::Node: both public
uap_add_library(uap_refiner
  SOURCES src/config.cpp src/problem.cpp src/nlp.cpp src/refiner.cpp
  PUBLIC uap_core::uap_core yaml-cpp PkgConfig::IPOPT)
# src/refiner.cpp replaces Ipopt 3.11's getrusage-based CpuTime / SysTime: every executable that
# links the refiner exports these definitions, so that libipopt's calls bind to them
target_link_options(uap_refiner INTERFACE
  "LINKER:--export-dynamic-symbol=_ZN5Ipopt7CpuTimeEv"
  "LINKER:--export-dynamic-symbol=_ZN5Ipopt7SysTimeEv")
uap_install_package(TARGETS uap_refiner
  DEPENDENCIES uap_core PkgConfig yaml-cpp
  CONFIG_EXTRA "pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)\n"
  SHARE config)

# uap_risk only for test_problem, which checks the risk term's harm against uap_risk's model;
# the library itself never depends on it (DESIGN §3: no planner depends on uap_risk)
if(BUILD_TESTING)
  find_package(uap_risk REQUIRED)
endif()
set(UAP_IPOPT_OPTIONS_FILE "${UAP_REPO_ROOT}/third_party_configs/ipopt/ipopt.opt")
uap_add_tests(TESTS test_nlp test_refiner test_config test_problem LIBS uap_refiner
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/test
  DEFINITIONS UAP_REFINER_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config/refiner.yaml"
              UAP_IPOPT_OPTIONS="${UAP_IPOPT_OPTIONS_FILE}")

uap_add_benchmark(bench_refiner LIBS uap_refiner INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/test
  DEFINITIONS UAP_IPOPT_OPTIONS="${UAP_IPOPT_OPTIONS_FILE}")
if(BUILD_TESTING)
  target_link_libraries(test_problem PRIVATE uap_risk::uap_risk)
endif()
