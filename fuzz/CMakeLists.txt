# libFuzzer targets for the product's input parsers (issue 21): a standalone project that compiles
# only the package sources each parser needs with clang-14 and -fsanitize=fuzzer,address,undefined.
# Built by ci/fuzz into build-fuzz/; not part of the colcon build (CI builds with gcc and does not fuzz).
cmake_minimum_required(VERSION 3.22)
project(uap_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
get_filename_component(REPO "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
set(PKG "${REPO}/packages")

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang (ci/fuzz configures with clang++-14)")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(pugixml REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Package code gets coverage feedback (fuzzer-no-link) and the sanitizers; a recoverable UBSan
# report would scroll by unseen, so every report aborts.
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined)
add_compile_options(${SANITIZE} -fsanitize=fuzzer-no-link -g -O1 -fno-omit-frame-pointer)
add_link_options(${SANITIZE} -fuse-ld=lld)
# A parser's translation unit also holds code the parser never calls (methods.cpp's factory
# registries reach every planner and predictor; dataset.cpp reads scenarios): the linker drops
# the unreferenced sections, and with them the references into packages not compiled here.
add_compile_options(-ffunction-sections -fdata-sections)
add_link_options(-Wl,--gc-sections)

# Package sources, by what they need (no CGAL, LibTorch, Ipopt or Fast DDS; FCL for the risk checks).
set(CORE_SOURCES ${PKG}/uap_core/src/geometry.cpp ${PKG}/uap_core/src/contracts.cpp ${PKG}/uap_core/src/goal.cpp)
set(INCLUDES ${PKG}/uap_core/include ${PKG}/uap_scenario/include ${PKG}/uap_risk/include
             ${PKG}/uap_prediction/include ${PKG}/uap_sim/include ${PKG}/uap_sampling_planner/include
             ${PKG}/uap_refiner/include ${PKG}/uap_generator/include ${PKG}/uap_dds/include)

add_library(fuzz_core STATIC ${CORE_SOURCES})
target_include_directories(fuzz_core PUBLIC ${INCLUDES})
target_link_libraries(fuzz_core PUBLIC Eigen3::Eigen)

# fuzz_target(NAME SOURCES ... LIBS ...): a libFuzzer executable NAME from fuzz/NAME.cpp.
function(fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE fuzz_core ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# (a) CommonRoad XML -> read_scenario_string
fuzz_target(fuzz_commonroad
  SOURCES ${PKG}/uap_scenario/src/model.cpp ${PKG}/uap_scenario/src/reader.cpp
  LIBS pugixml::pugixml)

# (b) risk case JSON -> parse_risk_case + evaluate_case (every risk model)
file(GLOB RISK_SOURCES ${PKG}/uap_risk/src/*.cpp)
fuzz_target(fuzz_risk_case
  SOURCES ${RISK_SOURCES} ${PKG}/uap_core/src/collision.cpp
  LIBS nlohmann_json::nlohmann_json yaml-cpp fcl)

# (c) model config YAML -> parse_model_config (the part of uap_prediction without LibTorch)
fuzz_target(fuzz_model_config
  SOURCES ${PKG}/uap_prediction/src/model_config.cpp ${PKG}/uap_prediction/src/features.cpp
          ${PKG}/uap_prediction/src/dataset.cpp
  LIBS yaml-cpp)

# (c) methods.yaml -> MethodRegistry::load. methods.cpp also holds the factory registries, which
# reach every planner, predictor and risk model; the loader uses none of them, so the linker drops
# the unreferenced sections (--gc-sections above) and with them the references into those packages.
fuzz_target(fuzz_method_file
  SOURCES ${PKG}/uap_sim/src/methods.cpp ${PKG}/uap_sim/src/config_paths.cpp
  LIBS yaml-cpp)
target_compile_definitions(fuzz_method_file PRIVATE UAP_REPO_ROOT="${REPO}"
  UAP_SIM_INSTALL_SHARE="${REPO}/install/share/uap_sim" UAP_SIM_SOURCE_DIR="${PKG}/uap_sim")

# (c) experiment plan YAML -> load_experiment_plan. The loader lists the registered planner types,
# which runs methods.cpp's registry set-up, and that names the factories of every planner and
# predictor (sampling, refined: Ipopt; network: LibTorch). The plan loader's own sources are
# compiled here (instrumented); the planner, predictor and generator packages it only names come
# from the gcc build (ci/build's install/), uninstrumented. Without that build the target is skipped.
set(UAP_INSTALL "${REPO}/install" CACHE PATH "the colcon install of the gcc build (ci/build)")
if(EXISTS "${UAP_INSTALL}/share/uap_experiments/cmake")
  list(APPEND CMAKE_PREFIX_PATH "${UAP_INSTALL}")
  find_package(uap_experiments REQUIRED)
  fuzz_target(fuzz_experiment_plan
    SOURCES ${PKG}/uap_experiments/src/plan.cpp ${PKG}/uap_sim/src/methods.cpp ${PKG}/uap_sim/src/config_paths.cpp
            ${PKG}/uap_sim/src/perception.cpp ${PKG}/uap_sampling_planner/src/config.cpp
    LIBS uap_experiments::uap_experiments yaml-cpp)
  target_include_directories(fuzz_experiment_plan BEFORE PRIVATE ${PKG}/uap_experiments/include)
  target_compile_definitions(fuzz_experiment_plan PRIVATE UAP_FUZZ_REPO_ROOT="${REPO}" UAP_REPO_ROOT="${REPO}"
    UAP_SIM_INSTALL_SHARE="${UAP_INSTALL}/share/uap_sim" UAP_SIM_SOURCE_DIR="${PKG}/uap_sim")
else()
  message(STATUS "fuzz_experiment_plan skipped: no gcc build in ${UAP_INSTALL} (run ci/build first)")
endif()

# (d) CDR bytes -> the fastddsgen types (Fast CDR) -> from_msg (convert.cpp)
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/generated/uap_dds/msg)
add_custom_command(
  OUTPUT ${GEN}/uap_msgs.cxx ${GEN}/uap_msgs.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN}
  COMMAND ${FASTDDSGEN} -replace -d ${GEN} ${PKG}/uap_dds/idl/uap_msgs.idl
  DEPENDS ${PKG}/uap_dds/idl/uap_msgs.idl
  COMMENT "fastddsgen uap_msgs.idl"
  VERBATIM)
set_source_files_properties(${GEN}/uap_msgs.cxx PROPERTIES COMPILE_OPTIONS "-w")
foreach(t fuzz_dds_convert dds_seeds)
  if(t STREQUAL "dds_seeds")
    add_executable(${t} dds_seeds.cpp ${GEN}/uap_msgs.cxx ${PKG}/uap_dds/src/convert.cpp)
    target_link_libraries(${t} PRIVATE fuzz_core)
  else()
    fuzz_target(${t} SOURCES ${GEN}/uap_msgs.cxx ${PKG}/uap_dds/src/convert.cpp)
  endif()
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(${t} PRIVATE fastcdr)
endforeach()
