# `cmake --install build --prefix P`: the command-line programs, the libraries, the headers and
# a CMake package, so that an application does
#   find_package(plcbc REQUIRED)
#   target_link_libraries(app PRIVATE plcbc::empc)   # or plcbc::envs, plcbc::rl_config,
#                                                    # plcbc::experiments, plcbc::learn
# Included at the end of the top-level CMakeLists.txt, after every target exists.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The programs (plcbc, and plcbc-learn beside it with libtorch) are installed by the
# top-level CMakeLists.txt's install(TARGETS ${PLCBC_PROGRAMS}), into bin/ together.

# The libraries, exported as plcbc::empc, plcbc::envs, plcbc::rl_config, plcbc::experiments
# and, with libtorch, plcbc::learn (clone/ and rl/: the exact network and the trainer).
set(_plcbc_exported plcbc_empc plcbc_envs plcbc_rl_config plcbc_experiments)
if(TARGET plcbc_learn)
  list(APPEND _plcbc_exported plcbc_learn)
endif()
foreach(_t ${_plcbc_exported})
  string(REPLACE "plcbc_" "" _name ${_t})
  set_target_properties(${_t} PROPERTIES EXPORT_NAME ${_name})
endforeach()
install(TARGETS ${_plcbc_exported} EXPORT plcbcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Headers keep their src/ layout: #include "pwa/law_io.h" (or <plcbc/pwa/law_io.h>).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/plcbc
        FILES_MATCHING PATTERN "*.h")

set(_plcbc_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/plcbc)
install(EXPORT plcbcTargets NAMESPACE plcbc:: DESTINATION ${_plcbc_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/plcbcConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/plcbcConfig.cmake
                              INSTALL_DESTINATION ${_plcbc_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/plcbcConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/plcbcConfig.cmake ${PROJECT_BINARY_DIR}/plcbcConfigVersion.cmake
        DESTINATION ${_plcbc_cmake_dir})
