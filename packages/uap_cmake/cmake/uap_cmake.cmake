# The project's CMake conventions in one place, as ament_cmake does for ROS 2 packages. A package's
# CMakeLists.txt says only what is particular to it:
#
#   project(uap_x VERSION 0.1.0 LANGUAGES CXX)
#   find_package(uap_cmake REQUIRED)
#   uap_package()                                    # C++20, PIC, Release by default, CTest
#   find_package(uap_core REQUIRED)
#   uap_add_library(uap_x SOURCES src/a.cpp PUBLIC uap_core::uap_core PRIVATE yaml-cpp)
#   uap_install_package(TARGETS uap_x DEPENDENCIES uap_core SHARE config)
#   uap_add_tests(LIBS uap_x TESTS test_a test_b)
#   uap_add_benchmark(bench_x LIBS uap_x)

# The warnings every target of the project compiles with.
set(UAP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)

# The project's defaults; call right after project(). CTest comes first: some find_package calls
# (CGAL) turn BUILD_TESTING off when it is not defined yet. UAP_REPO_ROOT: the repository root.
macro(uap_package)
  include(CTest)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
  endif()
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  get_filename_component(UAP_REPO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
endmacro()

# uap_add_library(NAME SOURCES src... [PUBLIC deps...] [PRIVATE deps...])
# A static library NAME with the alias NAME::NAME, the project's warnings and include/ as its
# public include folder (build and install trees).
function(uap_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "uap_add_library(${name}): no SOURCES")
  endif()
  add_library(${name} ${ARG_SOURCES})
  add_library(${name}::${name} ALIAS ${name})
  target_compile_options(${name} PRIVATE ${UAP_WARNINGS})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
endfunction()

# uap_install_package(TARGETS t... [DEPENDENCIES pkg...] [CONFIG_EXTRA "cmake code"] [SHARE dir...])
# Installs include/, the targets (exported as <project>::<target>), <project>Config.cmake (which
# finds each of DEPENDENCIES with find_dependency — a static library's private links included —
# then runs CONFIG_EXTRA) with its version file, and each SHARE folder as share/<project>/<dir>.
function(uap_install_package)
  cmake_parse_arguments(ARG "" "CONFIG_EXTRA" "TARGETS;DEPENDENCIES;SHARE" ${ARGN})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  install(TARGETS ${ARG_TARGETS} EXPORT ${PROJECT_NAME}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT ${PROJECT_NAME}Targets NAMESPACE ${PROJECT_NAME}:: DESTINATION share/${PROJECT_NAME}/cmake)
  set(UAP_CONFIG_DEPENDENCIES "")
  foreach(dep IN LISTS ARG_DEPENDENCIES)
    string(APPEND UAP_CONFIG_DEPENDENCIES "find_dependency(${dep})\n")
  endforeach()
  string(APPEND UAP_CONFIG_DEPENDENCIES "${ARG_CONFIG_EXTRA}")
  configure_package_config_file(${UAP_CMAKE_DIR}/uap_packageConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}Config.cmake
    INSTALL_DESTINATION share/${PROJECT_NAME}/cmake)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}ConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}Config.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/${PROJECT_NAME}ConfigVersion.cmake
    DESTINATION share/${PROJECT_NAME}/cmake)
  foreach(dir IN LISTS ARG_SHARE)
    install(DIRECTORY ${dir}/ DESTINATION share/${PROJECT_NAME}/${dir})
  endforeach()
endfunction()

# An executable of the project's tests and benchmarks: its libraries, the warnings, optional
# definitions and include folders (lists, may be empty).
function(_uap_add_executable name source libs definitions includes)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${libs})
  target_compile_options(${name} PRIVATE ${UAP_WARNINGS})
  if(definitions)
    target_compile_definitions(${name} PRIVATE ${definitions})
  endif()
  if(includes)
    target_include_directories(${name} PRIVATE ${includes})
  endif()
endfunction()

# uap_add_tests(TESTS name... LIBS lib... [DEFINITIONS def...] [INCLUDES dir...] [TIMEOUT s])
# One GoogleTest executable per name from test/<name>.cpp, linked to LIBS and gtest_main, with the
# project's warnings; its tests are discovered into CTest (TIMEOUT: per test, 3 times as long in a
# sanitized build; default CTest's).
function(uap_add_tests)
  if(NOT BUILD_TESTING)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TIMEOUT" "TESTS;LIBS;DEFINITIONS;INCLUDES" ${ARGN})
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # Listing the tests runs the binary; under ASan on a loaded 2-core machine a binary that loads
  # LibTorch and the method registry (uap_experiments' test_every_method) took over 60 s to list.
  set(_uap_discovery_timeout 300)
  if(ARG_TIMEOUT AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    # A sanitized build (ci/sanitize) runs 3-5 times slower; the timeout is there to stop a hang, not
    # to time the test (uap_sim's witness tests took 63-103 s alone under ASan, over 600 s on a
    # loaded machine).
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * 3")
  endif()
  foreach(t IN LISTS ARG_TESTS)
    _uap_add_executable(${t} test/${t}.cpp "${ARG_LIBS};GTest::gtest_main" "${ARG_DEFINITIONS}" "${ARG_INCLUDES}")
    if(ARG_TIMEOUT)
      gtest_discover_tests(${t} DISCOVERY_TIMEOUT ${_uap_discovery_timeout} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
    else()
      gtest_discover_tests(${t} DISCOVERY_TIMEOUT ${_uap_discovery_timeout})
    endif()
  endforeach()
endfunction()

# uap_add_benchmark(NAME LIBS lib... [DEFINITIONS def...] [INCLUDES dir...] [TIMEOUT s] [ENVIRONMENT K=V...])
# A Google Benchmark executable from bench/<name>.cpp, installed to lib/<project>, and a smoke test
# that runs it briefly (benchmarks keep compiling and running; they are never timed tests). Skipped
# when Google Benchmark is not installed.
function(uap_add_benchmark name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LIBS;DEFINITIONS;INCLUDES;ENVIRONMENT" ${ARGN})
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    return()
  endif()
  _uap_add_executable(${name} bench/${name}.cpp "${ARG_LIBS};benchmark::benchmark" "${ARG_DEFINITIONS}" "${ARG_INCLUDES}")
  install(TARGETS ${name} RUNTIME DESTINATION lib/${PROJECT_NAME})
  if(BUILD_TESTING)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001)
    if(ARG_TIMEOUT)
      set_tests_properties(${name}_smoke PROPERTIES TIMEOUT ${ARG_TIMEOUT})
    endif()
    if(ARG_ENVIRONMENT)
      set_tests_properties(${name}_smoke PROPERTIES ENVIRONMENT "${ARG_ENVIRONMENT}")
    endif()
  endif()
endfunction()

set(UAP_CMAKE_DIR "${CMAKE_CURRENT_LIST_DIR}")
