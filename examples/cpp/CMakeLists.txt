# An application of the installed plcbc library:
#   cmake --install build --prefix "$HOME/plcbc"          # in plcbc's source tree
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH="$HOME/plcbc"
#   cmake --build build-example && ./build-example/solve_certify_export configs/double_integrator_n5.yaml law.h
#   ./build-example/own_env run-cart 12     # with libtorch: PLCBC on an environment of your own
cmake_minimum_required(VERSION 3.18)
project(plcbc_example LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(plcbc REQUIRED)
add_executable(solve_certify_export main.cpp)
target_link_libraries(solve_certify_export PRIVATE plcbc::empc)

# PLCBC's trainer on an environment written in the example (plcbc::learn: plcbc built with
# libtorch).
if(TARGET plcbc::learn)
  add_executable(own_env own_env.cpp)
  target_link_libraries(own_env PRIVATE plcbc::learn)
endif()
