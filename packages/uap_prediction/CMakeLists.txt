# uap_prediction: predictors producing uap_core::PredictionSet: the constant-velocity baseline and the
# uncertainty-aware network (LibTorch, kept out of public headers), datasets, training, metrics.
cmake_minimum_required(VERSION 3.22)
project(uap_prediction VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

find_package(uap_core REQUIRED)
find_package(uap_scenario REQUIRED)
find_package(Torch REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

uap_add_library(uap_prediction
  SOURCES src/constant_velocity.cpp src/features.cpp src/dataset.cpp src/model_config.cpp src/network.cpp
          src/training.cpp src/network_predictor.cpp src/packed_ensemble.cpp src/gru_gates.cpp src/metrics.cpp src/flops.cpp
  PUBLIC uap_core::uap_core uap_scenario::uap_scenario
  PRIVATE ${TORCH_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json)
# Lets GCC if-convert the branch-free exp's clamps and vectorise the GRU gates (does not change
# any value: it only drops the assumption that a float compare may trap).
set_source_files_properties(src/gru_gates.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
uap_install_package(TARGETS uap_prediction
  DEPENDENCIES uap_core uap_scenario Torch yaml-cpp nlohmann_json
  SHARE config)

uap_add_tests(TESTS test_constant_velocity test_features test_metrics test_flops LIBS uap_prediction)
uap_add_tests(TESTS test_model_config LIBS uap_prediction
  DEFINITIONS UAP_PREDICTION_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
# Uses the internal LibTorch header (src/network_impl.hpp) for the loss tests.
uap_add_tests(TESTS test_network test_cvae LIBS uap_prediction ${TORCH_LIBRARIES}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/src TIMEOUT 120)

# The fused GRU gates (internal header src/gru_gates.hpp).
uap_add_tests(TESTS test_gru_gates LIBS uap_prediction INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/src)

uap_add_tests(TESTS test_network_predictor LIBS uap_prediction TIMEOUT 300
  DEFINITIONS UAP_PREDICTION_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models" UAP_SCENARIOS_DIR="${UAP_REPO_ROOT}/scenarios")

uap_add_benchmark(bench_network_predictor LIBS uap_prediction
  DEFINITIONS UAP_PREDICTION_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
