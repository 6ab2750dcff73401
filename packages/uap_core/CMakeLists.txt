# uap_core: contracts, occupancy (CGAL), collision (FCL), Frenet reference path, atomic files,
# progress bars and worker processes.
cmake_minimum_required(VERSION 3.22)
project(uap_core VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()  # CTest before find_package(CGAL), which otherwise turns BUILD_TESTING off

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(fcl 0.7 REQUIRED)

set(UAP_CORE_PLAIN_SOURCES src/geometry.cpp src/collision.cpp src/reference_path.cpp src/contracts.cpp
  src/atomic_file.cpp src/goal.cpp src/progress.cpp src/parallel.cpp)
# CGAL and FCL stay private: no public header includes them (compile cost, see TOOLCHAIN).
uap_add_library(uap_core
  SOURCES src/occupancy.cpp ${UAP_CORE_PLAIN_SOURCES}
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL fcl)
# CGAL's -frounding-math (needed by its interval filters) costs ~20% on the Frenet hot path;
# only occupancy.cpp uses CGAL, so the other sources opt out.
set_source_files_properties(${UAP_CORE_PLAIN_SOURCES} PROPERTIES COMPILE_OPTIONS -fno-rounding-math)
# Under ci/sanitize, UBSan's vptr check rejects a downcast inside CGAL 5.5's arrangement iterators
# (CGAL/Arrangement_2/Arrangement_2_iterators.h:458, reached from DrivableArea's polygon-set join):
# a third-party report, not this project's code. Only the translation units that include CGAL
# (occupancy.cpp, and test_collision below) skip that one check; every other check stays on.
set_source_files_properties(src/occupancy.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
# uap_core is a static library: its private CGAL / FCL links reach the final link of every consumer.
uap_install_package(TARGETS uap_core
  DEPENDENCIES "Eigen3 3.4 NO_MODULE" CGAL "fcl 0.7"
  SHARE config)

uap_add_tests(TESTS test_geometry test_occupancy test_collision test_reference_path test_contracts test_atomic_file
                    test_goal test_progress test_parallel test_yaml_file
  LIBS uap_core)
# the CGAL-vs-FCL agreement test needs CGAL directly (and skips UBSan's vptr check, as occupancy.cpp)
if(BUILD_TESTING)
  # yaml_file.hpp is header-only: uap_core does not link yaml-cpp, the packages that include it do
  find_package(yaml-cpp REQUIRED)
  target_link_libraries(test_yaml_file PRIVATE yaml-cpp)
  target_link_libraries(test_collision PRIVATE CGAL::CGAL)
  target_compile_options(test_collision PRIVATE -fno-sanitize=vptr)
endif()

uap_add_benchmark(bench_core LIBS uap_core)
