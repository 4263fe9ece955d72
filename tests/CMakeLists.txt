find_package(GTest REQUIRED)
include(GoogleTest)

# Core tests: everything under tests/ except the optional mujoco/ and mpi/ parts.
file(GLOB_RECURSE SGES_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(FILTER SGES_CORE_TESTS EXCLUDE REGEX "/tests/(mujoco|mpi)/")
add_executable(sges_tests ${SGES_CORE_TESTS})
target_link_libraries(sges_tests PRIVATE sges::sges sges_experiments GTest::gtest GTest::gtest_main sges_warnings)
target_compile_definitions(sges_tests PRIVATE SGES_CLI_PATH="$<TARGET_FILE:sges_cli>")
target_include_directories(sges_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(sges_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

if(TARGET sges_mujoco AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco)
  add_subdirectory(mujoco)
endif()
if(TARGET sges_mpi AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mpi)
  add_subdirectory(mpi)
else()
  message(STATUS "sges: built without MPI; the MPI tests (label mpi) are not registered")
endif()

# A short libFuzzer run of the checkpoint and config readers and of the saved-state loaders, built at -O0 to
# compile faster (the longer runs' figures are in docs/robustness.md).
find_program(SGES_CLANGXX clang++)
if(SGES_CLANGXX)
  add_test(NAME fuzz_smoke COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh 10 ${PROJECT_BINARY_DIR}/fuzz)
  set_tests_properties(fuzz_smoke PROPERTIES LABELS fuzz TIMEOUT 900 ENVIRONMENT FUZZ_OPT=-O0)
else()
  message(STATUS "clang++ not found: the fuzz smoke test is not registered")
endif()

# The installed package used as a user's project would use it: installed into a fresh prefix, examples/
# built against it through find_package(sges) with the components this build has, and run (label install).
if(SGES_ENABLE_INSTALL)
  set(_sges_components "")
  if(TARGET sges_mujoco)
    list(APPEND _sges_components mujoco)
  endif()
  if(TARGET sges_mpi AND SGES_MPI_RUN)
    list(APPEND _sges_components mpi)
  endif()
  add_test(NAME install_consumer
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_install.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_BINARY_DIR}/install_check "${_sges_components}" ${SGES_MPI_RUN})
  set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600)
endif()
