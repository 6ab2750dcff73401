# colcon defaults (COLCON_DEFAULTS_FILE, set by ci/build and ci/test).
build:
  cmake-args:
    - -DCMAKE_BUILD_TYPE=Release
    - -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
test:
  ctest-args:
    - --output-on-failure
