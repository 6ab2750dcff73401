# uap_cmake: the CMake helpers every UAP package uses (cmake/uap_cmake.cmake).
cmake_minimum_required(VERSION 3.22)
project(uap_cmake VERSION 0.1.0 LANGUAGES NONE)

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/uap_cmakeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uap_cmakeConfig.cmake
  INSTALL_DESTINATION share/uap_cmake/cmake)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uap_cmakeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/uap_cmakeConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uap_cmakeConfigVersion.cmake
  cmake/uap_cmake.cmake
  cmake/uap_packageConfig.cmake.in
  DESTINATION share/uap_cmake/cmake)

# The test: a sample package built with the functions from this build tree.
include(CTest)
if(BUILD_TESTING)
  foreach(f uap_cmake.cmake uap_packageConfig.cmake.in)
    configure_file(cmake/${f} ${CMAKE_CURRENT_BINARY_DIR}/${f} COPYONLY)
  endforeach()
  add_test(NAME uap_cmake_builds_a_sample_package
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/test/sample
            -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/sample -DUAP_CMAKE_DIR=${CMAKE_CURRENT_BINARY_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/check_sample.cmake)
  set_tests_properties(uap_cmake_builds_a_sample_package PROPERTIES TIMEOUT 300)
endif()
