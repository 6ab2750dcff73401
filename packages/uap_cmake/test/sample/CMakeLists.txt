# A minimal package built with uap_cmake's functions (uap_cmake's own test): a library, its
# install and config file, and one GoogleTest executable.
cmake_minimum_required(VERSION 3.22)
project(uap_sample VERSION 0.1.0 LANGUAGES CXX)
find_package(uap_cmake REQUIRED)
uap_package()
uap_add_library(uap_sample SOURCES src/sample.cpp)
uap_install_package(TARGETS uap_sample)
uap_add_tests(TESTS test_sample LIBS uap_sample DEFINITIONS UAP_SAMPLE_ANSWER=42)
