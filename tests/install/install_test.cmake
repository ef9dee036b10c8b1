# ctest: `cmake --install` into a fresh prefix, then examples/cpp configured with
# find_package(plcbc) against that prefix only, built, and run on a shipped problem.
# Arguments: -DBUILD_DIR= (the configured plcbc build) -DSOURCE_DIR= -DWORK_DIR= (scratch).
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(RUN_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# What the install promises: the program, a library, a header and the package files.
file(GLOB_RECURSE config ${prefix}/*/plcbcConfig.cmake)
file(GLOB_RECURSE empc ${prefix}/*/libplcbc_empc.a)
foreach(f ${prefix}/bin/plcbc ${prefix}/include/plcbc/mpqp/mpqp_solver.h)
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
if(NOT config OR NOT empc)
  message(FATAL_ERROR "not installed: plcbcConfig.cmake or libplcbc_empc.a under ${prefix}")
endif()
run(${prefix}/bin/plcbc --help)
# With libtorch, plcbc hands the learning commands to plcbc-learn, installed beside it.
if(EXISTS ${BUILD_DIR}/plcbc-learn)
  run(${prefix}/bin/plcbc train --help)
endif()

# The example sees the installed copy only (no source or build tree on its paths).
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/cpp -B ${WORK_DIR}/example
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/example)
run(${WORK_DIR}/example/solve_certify_export ${SOURCE_DIR}/configs/double_integrator_n5.yaml
    ${WORK_DIR}/law.h)
# 21 regions: the independent oracle's count for this problem (docs/mpqp.md).
foreach(expected "double_integrator_n5: 21 regions" "0 holes, 0 overlaps" "KKT on every region: proven")
  string(FIND "${RUN_OUTPUT}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the example's output lacks '${expected}':\n${RUN_OUTPUT}")
  endif()
endforeach()
# The problem built in code is the same problem.
run(${WORK_DIR}/example/solve_certify_export)
string(FIND "${RUN_OUTPUT}" "double_integrator_n5: 21 regions" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the built-in problem gave:\n${RUN_OUTPUT}")
endif()
if(NOT EXISTS ${WORK_DIR}/law.h)
  message(FATAL_ERROR "the example wrote no C header")
endif()
# The Python package, imported from the prefix alone (with libtorch: its clone of a law).
if(EXISTS ${BUILD_DIR}/python/plcbc/__init__.py)
  file(GLOB_RECURSE module ${prefix}/*/python3/dist-packages/plcbc/_plcbc*.so)
  if(NOT module)
    message(FATAL_ERROR "not installed: the Python package plcbc under ${prefix}")
  endif()
  get_filename_component(package ${module} DIRECTORY)
  get_filename_component(site ${package} DIRECTORY)
  # (Lines, not semicolons: run() passes its arguments as a CMake list.)
  set(check "import os, plcbc
assert plcbc.__file__.startswith(os.environ['PREFIX']), plcbc.__file__
law = plcbc.solve(plcbc.Problem.from_yaml('${SOURCE_DIR}/configs/double_integrator_n5.yaml'))
print(len(law))
print(plcbc.clone(law).regions if plcbc.Clone else len(law))")
  run(${CMAKE_COMMAND} -E env PREFIX=${prefix}
      PYTHONPATH=${site} /usr/bin/python3 -c "${check}")
  if(NOT RUN_OUTPUT STREQUAL "21\n21\n")
    message(FATAL_ERROR "the installed Python package gave:\n${RUN_OUTPUT}")
  endif()
endif()
# With libtorch: the trainer on the example's own environment, 8 episodes.
if(EXISTS ${BUILD_DIR}/plcbc-learn)
  if(NOT EXISTS ${WORK_DIR}/example/own_env)
    message(FATAL_ERROR "plcbc has libtorch but the example own_env was not built (plcbc::learn)")
  endif()
  run(${WORK_DIR}/example/own_env ${WORK_DIR}/run 8)
  foreach(expected "trained 8 episodes" "law: ")
    string(FIND "${RUN_OUTPUT}" "${expected}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "own_env's output lacks '${expected}':\n${RUN_OUTPUT}")
    endif()
  endforeach()
  foreach(f progress.csv checkpoint.pt final_episode.csv)
    if(NOT EXISTS ${WORK_DIR}/run/${f})
      message(FATAL_ERROR "own_env's run directory lacks ${f}")
    endif()
  endforeach()
endif()
file(REMOVE_RECURSE ${WORK_DIR})
