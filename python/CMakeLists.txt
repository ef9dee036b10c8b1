# The Python package `plcbc` (pybind11): build/python/plcbc/ holds __init__.py and the compiled
# _plcbc module, so `PYTHONPATH=build/python /usr/bin/python3 -c "import plcbc"` works from the
# build tree; `cmake --install build --prefix P` puts the package in P/lib/python3/dist-packages
# (on the path of Debian's python3 for P = /usr/local; else PYTHONPATH=P/lib/python3/dist-packages).
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian's Python, which has numpy and pybind11")
find_package(Python COMPONENTS Interpreter Development REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# With libtorch the module also holds plcbc.clone and plcbc.train (learn.cpp, plcbc_learn).
if(TARGET plcbc_learn)
  pybind11_add_module(_plcbc module.cpp learn.cpp)
  target_link_libraries(_plcbc PRIVATE plcbc_learn)
else()
  pybind11_add_module(_plcbc module.cpp)
endif()
target_link_libraries(_plcbc PRIVATE plcbc_empc plcbc_envs)
target_include_directories(_plcbc PRIVATE ${PROJECT_SOURCE_DIR}/src)
# plcbc.train(variant=...) reads configs/rl/ of the source tree, as `plcbc train --variant` does.
target_compile_definitions(_plcbc PRIVATE PLCBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(_plcbc PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/plcbc)
configure_file(plcbc/__init__.py ${CMAKE_BINARY_DIR}/python/plcbc/__init__.py COPYONLY)
install(TARGETS _plcbc LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/plcbc)
install(FILES plcbc/__init__.py DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/plcbc)
