# uap_cmake's test: configure, build, test and install the sample package with the functions, then
# check the installed config file. Arguments: -DSOURCE=<sample> -DBINARY=<dir> -DUAP_CMAKE_DIR=<dir>.
file(REMOVE_RECURSE "${BINARY}")
foreach(step
    "${CMAKE_COMMAND};-S;${SOURCE};-B;${BINARY}/build;-Duap_cmake_DIR=${UAP_CMAKE_DIR};-DCMAKE_INSTALL_PREFIX=${BINARY}/install"
    "${CMAKE_COMMAND};--build;${BINARY}/build"
    "${CMAKE_CTEST_COMMAND};--test-dir;${BINARY}/build;--output-on-failure"
    "${CMAKE_COMMAND};--install;${BINARY}/build")
  execute_process(COMMAND ${step} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "uap_cmake sample: '${step}' failed (${rc})")
  endif()
endforeach()
foreach(f share/uap_sample/cmake/uap_sampleConfig.cmake share/uap_sample/cmake/uap_sampleTargets.cmake
          include/uap_sample/sample.hpp)
  if(NOT EXISTS "${BINARY}/install/${f}")
    message(FATAL_ERROR "uap_cmake sample: ${f} not installed")
  endif()
endforeach()
