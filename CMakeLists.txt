cmake_minimum_required(VERSION 3.18)
project(plcbc VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PLCBC_WITH_TORCH "Build clone/ and rl/ (needs libtorch)" ON)
option(PLCBC_BUILD_TESTS "Build GoogleTest tests" ON)
option(PLCBC_BUILD_BENCH "Build the benchmarks of bench/ (each prints its figures)" ON)
option(PLCBC_BUILD_PYTHON "Build the Python package (python/; needs python3-pybind11)" ON)
# Off: `plcbc` has no MPI and refuses to run under mpirun (exit 2). On: `mpirun -np K plcbc
# solve` splits the explicit solve over K ranks (docs/mpqp.md); not under mpirun, the same program
# as without. scripts/setup.sh installs OpenMPI and turns it on.
option(PLCBC_WITH_MPI "Build plcbc solve to run on MPI ranks (needs an MPI: libopenmpi-dev)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
if(PLCBC_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "PLCBC_WITH_MPI is ON but CMake's FindMPI found no MPI for C++: install "
                        "libopenmpi-dev and openmpi-bin, or configure with -DPLCBC_WITH_MPI=OFF")
  endif()
endif()
if(PLCBC_WITH_TORCH)
  # The learners' matrix products (src/rl/nn.cpp).
  pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
endif()

# Each folder is one stage of the data flow; sources are globbed so a new file needs no CMake edit.
function(plcbc_folder_sources out folder)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${folder}/*.cpp)
  set(${out} ${_srcs} PARENT_SCOPE)
endfunction()

# --- Explicit MPC library: control -> mpqp -> pwa (no libtorch) ---
plcbc_folder_sources(COMMON_SRC common)
plcbc_folder_sources(CONTROL_SRC control)
plcbc_folder_sources(MPQP_SRC mpqp)
plcbc_folder_sources(PWA_SRC pwa)
add_library(plcbc_empc STATIC ${COMMON_SRC} ${CONTROL_SRC} ${MPQP_SRC} ${PWA_SRC})
target_include_directories(plcbc_empc PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
                                             $<INSTALL_INTERFACE:include/plcbc>)
target_link_libraries(plcbc_empc PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
                                        TBB::tbb PkgConfig::CLP PkgConfig::ZSTD)
target_compile_options(plcbc_empc PRIVATE -Wall -Wextra)

# --- Environments (no libtorch) ---
plcbc_folder_sources(ENVS_SRC envs)
# The env traffic-sumo runs SUMO in this process through libsumo (Debian package sumo, which
# scripts/setup.sh installs); without it the env is absent and make_env says so.
find_path(SUMO_INCLUDE_DIR libsumo/libsumo.h)
find_library(SUMO_LIBRARY sumocpp)
set(PLCBC_WITH_SUMO OFF)
if(SUMO_INCLUDE_DIR AND SUMO_LIBRARY)
  set(PLCBC_WITH_SUMO ON)
  message(STATUS "libsumo: ${SUMO_LIBRARY} (env traffic-sumo)")
else()
  message(STATUS "libsumo not found: no env traffic-sumo (install the package sumo)")
  list(REMOVE_ITEM ENVS_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src/envs/sumo_env.cpp)
endif()
add_library(plcbc_envs STATIC ${ENVS_SRC} src/envs/env.h)
set_target_properties(plcbc_envs PROPERTIES LINKER_LANGUAGE CXX)
target_link_libraries(plcbc_envs PUBLIC plcbc_empc)
if(PLCBC_WITH_SUMO)
  # PRIVATE: only the code that names SumoTrafficEnv sees PLCBC_WITH_SUMO (the tests of envs and
  # the bench add it), so the rest of the tree compiles the same with or without SUMO.
  target_include_directories(plcbc_envs SYSTEM PRIVATE ${SUMO_INCLUDE_DIR})
  target_link_libraries(plcbc_envs PUBLIC ${SUMO_LIBRARY})
  target_compile_definitions(plcbc_envs PRIVATE PLCBC_WITH_SUMO=1)
endif()
target_compile_options(plcbc_envs PRIVATE -Wall -Wextra)

# --- The training config and the progress.csv format: the torch-free part of rl/, which
# `plcbc train` writes and the studies read ---
set(RL_CONFIG_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src/rl/rl_config.cpp
                  ${CMAKE_CURRENT_SOURCE_DIR}/src/rl/progress.cpp)
add_library(plcbc_rl_config STATIC ${RL_CONFIG_SRC})
target_link_libraries(plcbc_rl_config PUBLIC plcbc_empc)
target_compile_options(plcbc_rl_config PRIVATE -Wall -Wextra)

# --- Experiment orchestration (runs `plcbc train` as processes; no libtorch) ---
plcbc_folder_sources(EXP_SRC experiments)
add_library(plcbc_experiments STATIC ${EXP_SRC})
target_link_libraries(plcbc_experiments PUBLIC plcbc_empc plcbc_envs plcbc_rl_config)
target_compile_options(plcbc_experiments PRIVATE -Wall -Wextra)

# --- Learning side: clone -> rl (libtorch) ---
add_library(plcbc INTERFACE)
target_link_libraries(plcbc INTERFACE plcbc_empc plcbc_envs plcbc_experiments)
if(PLCBC_WITH_TORCH)
  find_package(Torch REQUIRED)
  plcbc_folder_sources(CLONE_SRC clone)
  plcbc_folder_sources(RL_SRC rl)
  list(REMOVE_ITEM RL_SRC ${RL_CONFIG_SRC})
  add_library(plcbc_learn STATIC ${CLONE_SRC} ${RL_SRC} src/envs/env.h)
  set_target_properties(plcbc_learn PROPERTIES LINKER_LANGUAGE CXX)
  target_link_libraries(plcbc_learn PUBLIC plcbc_empc plcbc_envs plcbc_rl_config ${TORCH_LIBRARIES}
                                           PkgConfig::OPENBLAS)
  target_compile_definitions(plcbc_learn PUBLIC PLCBC_WITH_TORCH=1)
  target_compile_options(plcbc_learn PRIVATE -Wall -Wextra)
  target_link_libraries(plcbc INTERFACE plcbc_learn)
endif()

# --- The command line: `plcbc` (explicit MPC, environments, studies; no libtorch, so it starts
# in milliseconds) and, with libtorch, `plcbc-learn` beside it for the learning commands, which
# `plcbc` hands over to (apps/command.h, kLearnCommands). One file per subcommand. ---
file(GLOB APP_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
# One of the two sides of apps/mpi_launch.h: MPI's, or the refusal under mpirun.
if(PLCBC_WITH_MPI)
  list(REMOVE_ITEM APP_SRC ${CMAKE_CURRENT_SOURCE_DIR}/apps/mpi_launch_serial.cpp)
else()
  list(REMOVE_ITEM APP_SRC ${CMAKE_CURRENT_SOURCE_DIR}/apps/mpi_launch_mpi.cpp)
endif()
add_executable(plcbc_cli ${APP_SRC})
if(PLCBC_WITH_MPI)
  target_link_libraries(plcbc_cli PRIVATE MPI::MPI_CXX)
endif()
set_target_properties(plcbc_cli PROPERTIES OUTPUT_NAME plcbc)
target_link_libraries(plcbc_cli PRIVATE plcbc_empc plcbc_envs plcbc_experiments CLI11::CLI11)
target_include_directories(plcbc_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(plcbc_cli PRIVATE PLCBC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
set(PLCBC_TORCH_VERSION "")
if(PLCBC_WITH_TORCH)
  set(PLCBC_TORCH_VERSION "${Torch_VERSION}")
endif()
set(PLCBC_PROGRAMS plcbc_cli)
if(PLCBC_WITH_TORCH)
  file(GLOB LEARN_APP_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/learn/*.cpp)
  add_executable(plcbc_learn_cli ${LEARN_APP_SRC} apps/command.cpp apps/progress.cpp)
  set_target_properties(plcbc_learn_cli PROPERTIES OUTPUT_NAME plcbc-learn)
  target_link_libraries(plcbc_learn_cli PRIVATE plcbc CLI11::CLI11)
  target_include_directories(plcbc_learn_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(plcbc_learn_cli PRIVATE PLCBC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_dependencies(plcbc_cli plcbc_learn_cli)  # `plcbc train` needs it beside plcbc
  list(APPEND PLCBC_PROGRAMS plcbc_learn_cli)
endif()
foreach(program ${PLCBC_PROGRAMS})
  target_compile_definitions(${program} PRIVATE PLCBC_VERSION="${PROJECT_VERSION}"
    PLCBC_TORCH_VERSION="${PLCBC_TORCH_VERSION}" PLCBC_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
    PLCBC_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
endforeach()
install(TARGETS ${PLCBC_PROGRAMS} RUNTIME DESTINATION bin)

add_library(plcbc::empc ALIAS plcbc_empc)
add_library(plcbc::envs ALIAS plcbc_envs)
add_library(plcbc::experiments ALIAS plcbc_experiments)
add_library(plcbc::rl_config ALIAS plcbc_rl_config)
include(cmake/install.cmake)

if(PLCBC_BUILD_PYTHON)
  # The Python module is a shared library built from these static libraries.
  set_target_properties(plcbc_empc plcbc_envs plcbc_rl_config
                        PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(TARGET plcbc_learn)
    set_target_properties(plcbc_learn PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  add_subdirectory(python)
endif()
if(PLCBC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLCBC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
