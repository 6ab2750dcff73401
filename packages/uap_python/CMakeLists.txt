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
  set_tests_properties(pytest_uap PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_INSTALL_PREFIX}/${UAP_PYTHON_DIR}/..;UAP_BINARY=${CMAKE_INSTALL_PREFIX}/bin/uap;UAP_REPO_ROOT=${UAP_REPO_ROOT}")
endif()
