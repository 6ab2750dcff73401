# uap_python: the `uap` Python module (pybind11) over uap_scenario, uap_risk, uap_sim and
# uap_experiments. Installed into lib/python3.X/site-packages, which colcon puts on PYTHONPATH
# (`source install/setup.bash`).
cmake_minimum_required(VERSION 3.22)
project(uap_python VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()

# Debian's interpreter: ci/setup installs numpy, pytest and pybind11 for it (a python3 earlier on
# PATH, e.g. a pyenv one, has neither). -DPython_EXECUTABLE=... picks another one.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

find_package(uap_core REQUIRED)
find_package(uap_scenario REQUIRED)
find_package(uap_risk REQUIRED)
find_package(uap_sim REQUIRED)
find_package(uap_experiments REQUIRED)
find_package(nlohmann_json REQUIRED)

pybind11_add_module(_uap NO_EXTRAS src/module.cpp)  # no LTO: the static libraries are not LTO objects
target_compile_options(_uap PRIVATE ${UAP_WARNINGS})
target_link_libraries(_uap PRIVATE uap_experiments::uap_experiments uap_sim::uap_sim uap_risk::uap_risk
  uap_scenario::uap_scenario uap_core::uap_core nlohmann_json::nlohmann_json)

set(UAP_PYTHON_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages/uap)
install(TARGETS _uap LIBRARY DESTINATION ${UAP_PYTHON_DIR})
install(FILES python/uap/__init__.py DESTINATION ${UAP_PYTHON_DIR})

if(BUILD_TESTING)
  # pytest on the installed module (colcon installs before it tests); one ctest entry, and a JUnit
  # file per case that `colcon test-result` counts.
  add_test(NAME pytest_uap
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test
            --junitxml=${CMAKE_BINARY_DIR}/test_results/uap_python/pytest.xml)
  set(pytest_env "PYTHONPATH=${CMAKE_INSTALL_PREFIX}/${UAP_PYTHON_DIR}/..;UAP_BINARY=${CMAKE_INSTALL_PREFIX}/bin/uap;UAP_REPO_ROOT=${UAP_REPO_ROOT}")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    # ci/sanitize: the interpreter is not instrumented, so the ASan runtime has to be loaded before
    # it, and libstdc++ with it (else ASan finds no __cxa_throw to wrap and aborts on the module's
    # first exception). Leak checking is off for this test only: every allocation of a Python
    # process runs through the interpreter, which frees none of its own objects at exit (273 kB of
    # "leaks" in CPython and numpy, none in the module); the libraries the module wraps are
    # leak-checked by their own C++ tests. Every other check stays on.
    foreach(lib libasan.so libstdc++.so)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${lib} OUTPUT_VARIABLE path
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      list(APPEND preload ${path})
    endforeach()
    list(JOIN preload ":" preload)
    list(APPEND pytest_env "LD_PRELOAD=${preload}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  set_tests_properties(pytest_uap PROPERTIES TIMEOUT 600 ENVIRONMENT "${pytest_env}")
endif()
