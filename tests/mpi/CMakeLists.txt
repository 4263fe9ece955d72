# Tests of sges::mpi (label "mpi"), each run by mpirun on 2 ranks; registered only when MPI was found.
if(NOT SGES_MPI_RUN)  # set in the top-level CMakeLists.txt
  message(STATUS "sges: no mpiexec/mpirun found; the MPI tests are not registered")
  return()
endif()

add_executable(sges_mpi_tests mpi_evaluator_test.cc)
target_include_directories(sges_mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_CURRENT_SOURCE_DIR}/../rl)
target_link_libraries(sges_mpi_tests PRIVATE sges::mpi GTest::gtest sges_warnings)
add_test(NAME mpi.evaluator.np1 COMMAND ${SGES_MPI_RUN} -np 1 $<TARGET_FILE:sges_mpi_tests>)
add_test(NAME mpi.evaluator.np2 COMMAND ${SGES_MPI_RUN} -np 2 $<TARGET_FILE:sges_mpi_tests>)
set_tests_properties(mpi.evaluator.np1 mpi.evaluator.np2 PROPERTIES LABELS mpi TIMEOUT 60)

# The command line under mpirun: same output as one process, and failures that name the rank.
if(TARGET sges_cli)
  set(SGES_MPI_CLI_TEST ${CMAKE_CURRENT_SOURCE_DIR}/cli_mpi_test.sh)
  set(SGES_MPI_CLI_CASES run-same throws dies usage unwritable stop-one-rank)
  if(TARGET sges_mujoco)
    list(APPEND SGES_MPI_CLI_CASES train-same stop-resume)
  else()
    message(STATUS "sges: built without MuJoCo; the MPI training tests (mpi.cli.train-same, mpi.cli.stop-resume) are not registered")
  endif()
  foreach(case IN LISTS SGES_MPI_CLI_CASES)
    add_test(NAME mpi.cli.${case}
             COMMAND bash ${SGES_MPI_CLI_TEST} ${case} $<TARGET_FILE:sges_cli> ${SGES_MPI_RUN})
    # Alone they take 2-20 s; with the rest of the suite on 2 cores, oversubscribed ranks of the two stop
    # cases (a run of thousands of iterations, interrupted, then resumed) have taken over 60 s.
    set_tests_properties(mpi.cli.${case} PROPERTIES LABELS mpi TIMEOUT 180)
  endforeach()
endif()
