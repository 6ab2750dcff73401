# uap_tools: the `uap` command line.
cmake_minimum_required(VERSION 3.22)
project(uap_tools VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

find_package(uap_core REQUIRED)
find_package(uap_scenario REQUIRED)
find_package(uap_generator REQUIRED)
find_package(uap_sim REQUIRED)
find_package(uap_experiments REQUIRED)
find_package(uap_viz REQUIRED)
find_package(uap_risk REQUIRED)
find_package(uap_dds REQUIRED)
find_package(uap_prediction REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# The commands as a library, so tests call them in-process as well as through the binary.
add_library(uap_cli STATIC
  src/cmd_scenario.cpp src/cmd_sim.cpp src/cmd_risk.cpp src/cmd_dds.cpp src/cmd_prediction.cpp src/info.cpp
  src/samples.cpp src/subcommand.cpp)
target_include_directories(uap_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(uap_cli PRIVATE ${UAP_WARNINGS})
target_link_libraries(uap_cli PUBLIC uap_dds::uap_dds uap_experiments::uap_experiments uap_viz::uap_viz
  uap_sim::uap_sim uap_generator::uap_generator uap_prediction::uap_prediction uap_risk::uap_risk
  uap_scenario::uap_scenario uap_core::uap_core nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE yaml-cpp)

foreach(exe uap uap_write_samples)
  add_executable(${exe} src/${exe}_main.cpp)
  target_compile_options(${exe} PRIVATE ${UAP_WARNINGS})
  target_link_libraries(${exe} PRIVATE uap_cli CLI11::CLI11)
  install(TARGETS ${exe} RUNTIME DESTINATION bin)
endforeach()

uap_add_tests(TESTS test_cli test_cli_docs test_samples test_sim_cli test_risk_cli test_prediction_cli test_dds_cli test_experiments_cli test_bad_inputs test_determinism test_crash_safety
  LIBS uap_cli yaml-cpp
  DEFINITIONS UAP_BINARY="$<TARGET_FILE:uap>"
              UAP_REPO_ROOT="${UAP_REPO_ROOT}"
              UAP_SHARED_SCENARIOS="${UAP_REPO_ROOT}/../shared/scenarios/commonroad")
if(BUILD_TESTING)
  foreach(t test_cli test_cli_docs test_samples test_sim_cli test_risk_cli test_prediction_cli test_dds_cli test_experiments_cli test_bad_inputs test_determinism test_crash_safety)
    add_dependencies(${t} uap)
  endforeach()
endif()

# `uap experiments --slurm` on a real one-node cluster: ci/slurm-local starts munge, slurmctld and
# slurmd around the test and stops them after it. Where Slurm or munge is missing or the daemons do
# not come up, it exits 77 and ctest reports the test skipped (never passed).
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  # Three times as long in a sanitized build, as uap_add_tests does: the test's own waits for the
  # jobs (UAP_TIME_SCALE) and its limit below (under ASan the quick paper plan, local and on the
  # cluster, ran past 900 s, and its shards past the 400 s the test waited for the merge).
  set(slurm_scale 1)
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    set(slurm_scale 3)
  endif()
  _uap_add_executable(test_slurm_cluster test/test_slurm_cluster.cpp "GTest::gtest;yaml-cpp"
    "UAP_BINARY=\"$<TARGET_FILE:uap>\";UAP_REPO_ROOT=\"${UAP_REPO_ROOT}\";UAP_TIME_SCALE=${slurm_scale}" "")
  add_dependencies(test_slurm_cluster uap)
  # timeout stops the test before ctest's TIMEOUT would kill ci/slurm-local itself (SIGKILL: no trap,
  # the daemons would stay); on its SIGTERM ci/slurm-local's trap stops the cluster.
  math(EXPR slurm_limit "900 * ${slurm_scale}")
  math(EXPR slurm_ctest_limit "${slurm_limit} + 60")
  add_test(NAME test_slurm_cluster
    COMMAND ${UAP_REPO_ROOT}/ci/slurm-local run timeout --kill-after=10 ${slurm_limit} $<TARGET_FILE:test_slurm_cluster>)
  set_tests_properties(test_slurm_cluster PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${slurm_ctest_limit})
endif()
