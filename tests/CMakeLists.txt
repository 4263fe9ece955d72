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

# The Python package's tests (pytest, one ctest test per file, label python) and its examples (labels python
# and example), run with the interpreter the module was built for and the module in place.
if(TARGET sges_python)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _sges_no_pytest
                  OUTPUT_QUIET ERROR_QUIET)
  set(_sges_python_env "PYTHONPATH=${SGES_PYTHON_DIR}" "SGES_MODEL_DIR=${PROJECT_SOURCE_DIR}/models"
                       "MPLBACKEND=Agg")
  if(TARGET sges_cli)
    list(APPEND _sges_python_env "SGES_CLI=$<TARGET_FILE:sges_cli>")
  endif()
  if(_sges_no_pytest)
    message(STATUS "sges: ${Python3_EXECUTABLE} has no pytest (apt-get install python3-pytest): the Python "
                   "tests are not registered")
  else()
    file(GLOB _sges_pytests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/tests/test_*.py)
    foreach(_file ${_sges_pytests})
      get_filename_component(_name ${_file} NAME_WE)
      add_test(NAME python_${_name}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_file}
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/python/tests)
      set_tests_properties(python_${_name} PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT "${_sges_python_env}")
    endforeach()
  endif()
  file(GLOB _sges_pyexamples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/python/*.py)
  foreach(_file ${_sges_pyexamples})
    get_filename_component(_name ${_file} NAME_WE)
    add_test(NAME python_example_${_name} COMMAND ${Python3_EXECUTABLE} ${_file}
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(python_example_${_name} PROPERTIES LABELS "python;example" TIMEOUT 300
                                                           ENVIRONMENT "${_sges_python_env}")
  endforeach()
endif()
