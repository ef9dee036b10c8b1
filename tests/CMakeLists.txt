find_package(GTest REQUIRED)
include(GoogleTest)

# A test executable from the sources ARGN, its tests labelled `label`.
function(plcbc_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE plcbc GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PLCBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PLCBC_BINARY="$<TARGET_FILE:plcbc_cli>")
  add_dependencies(${name} plcbc_cli)  # with libtorch, plcbc_cli depends on plcbc-learn
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endfunction()

# The tests of rl/'s torch-free library (plcbc_rl_config) run without libtorch, as
# test_rl_config; the rest of tests/rl is test_rl.
set(PLCBC_RL_CONFIG_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/rl/rl_config_test.cpp
                          ${CMAKE_CURRENT_SOURCE_DIR}/rl/progress_test.cpp)

# One test executable per source folder: tests mirror src/.
function(plcbc_add_test_folder folder)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  list(REMOVE_ITEM _srcs ${PLCBC_RL_CONFIG_TESTS})
  if(NOT _srcs)
    return()
  endif()
  plcbc_add_test(test_${folder} ${folder} ${_srcs})
endfunction()

foreach(folder common control mpqp pwa envs experiments cli)
  plcbc_add_test_folder(${folder})
endforeach()
if(PLCBC_WITH_SUMO)  # tests/envs/test_sumo_env.cpp: traffic-sumo's tests, else its absence
  target_compile_definitions(test_envs PRIVATE PLCBC_WITH_SUMO=1)
endif()
plcbc_add_test(test_rl_config rl ${PLCBC_RL_CONFIG_TESTS})

# plcbc under mpirun: with MPI, the solve on 2 and 3 ranks against one process and the study
# grid against the process pool (tests/mpi/);
# without, the refusal (exit 2), when an mpirun is installed to try it with.
if(PLCBC_WITH_MPI)
  add_executable(serial_launch_probe mpi/serial_launch_probe.cpp
                                     ${PROJECT_SOURCE_DIR}/apps/mpi_launch_serial.cpp)
  target_include_directories(serial_launch_probe PRIVATE ${PROJECT_SOURCE_DIR}
                                                         ${PROJECT_SOURCE_DIR}/src)
  plcbc_add_test(test_mpi mpi ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_solve_test.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_reproduce_test.cpp)
  target_compile_definitions(test_mpi PRIVATE PLCBC_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                                              PLCBC_SERIAL_PROBE="$<TARGET_FILE:serial_launch_probe>")
  add_dependencies(test_mpi serial_launch_probe)
  # A rank killed mid-solve: rank 1 (rank 0 reports it), then rank 0.
  foreach(victim 1 0)
    add_test(NAME mpi.rank_${victim}_killed
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/rank_killed.sh ${MPIEXEC_EXECUTABLE}
                     $<TARGET_FILE:plcbc_cli> ${PROJECT_SOURCE_DIR}/configs/mass_spring_2m_n10.yaml
                     ${CMAKE_CURRENT_BINARY_DIR}/rank_${victim}_killed ${victim})
    set_tests_properties(mpi.rank_${victim}_killed PROPERTIES LABELS mpi)
  endforeach()
else()
  find_program(PLCBC_MPIRUN NAMES mpirun mpiexec)
  if(PLCBC_MPIRUN)
    add_test(NAME mpi.refused_without_mpi
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/refused_under_mpirun.sh ${PLCBC_MPIRUN}
                     $<TARGET_FILE:plcbc_cli> solve ${PROJECT_SOURCE_DIR}/configs/pendulum_n3.yaml
                     -o ${CMAKE_CURRENT_BINARY_DIR}/refused_without_mpi.bin)
    set_tests_properties(mpi.refused_without_mpi PROPERTIES LABELS mpi)
  endif()
endif()
if(PLCBC_WITH_TORCH)
  foreach(folder clone rl)
    plcbc_add_test_folder(${folder})
  endforeach()
endif()

# The installed library: cmake --install into a scratch prefix, examples/cpp built against it.
add_test(NAME install.examples_cpp
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_examples_cpp
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install.examples_cpp PROPERTIES LABELS install)
# The Python package's tests (pytest under Debian's /usr/bin/python3): a missing module fails.
if(PLCBC_BUILD_PYTHON)
  add_test(NAME python COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                               ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PLCBC_SOURCE_DIR=${PROJECT_SOURCE_DIR};PLCBC_BINARY=$<TARGET_FILE:plcbc_cli>")
endif()
