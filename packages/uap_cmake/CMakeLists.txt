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
