# uap_risk: collision probability, harm, every uncertainty-aware risk model, preliminary checks.
cmake_minimum_required(VERSION 3.22)
project(uap_risk VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

find_package(uap_core REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

# nlohmann-json is public (risk_case.hpp takes and returns json); yaml-cpp stays private.
uap_add_library(uap_risk
  SOURCES src/bivariate_normal.cpp src/plackett_kernel.cpp src/collision_probability.cpp src/harm.cpp
          src/calibration.cpp src/parameters.cpp src/risk_models_names.cpp src/risk_models_reductions.cpp
          src/risk_models_preparation.cpp src/risk_models_cr.cpp src/risk_models_checks.cpp src/risk_case.cpp
  PUBLIC uap_core::uap_core nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
uap_install_package(TARGETS uap_risk DEPENDENCIES uap_core nlohmann_json yaml-cpp SHARE config examples)

uap_add_tests(TESTS test_bivariate_normal test_collision_probability test_harm test_calibration test_parameters
                    test_risk_models test_risk_case
  LIBS uap_risk
  DEFINITIONS UAP_RISK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

uap_add_benchmark(bench_risk LIBS uap_risk)
