# Examples of sges::mpi, each run by mpirun on 2 ranks as a test (label "example").
file(GLOB SGES_MPI_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${SGES_MPI_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_mpi_${name} ${src})
  target_link_libraries(example_mpi_${name} PRIVATE sges::mpi sges_warnings)
  if(SGES_BUILD_TESTS AND SGES_MPI_RUN)  # SGES_MPI_RUN: the top-level CMakeLists.txt
    add_test(NAME example_mpi_${name}
             COMMAND ${SGES_MPI_RUN} -np 2 $<TARGET_FILE:example_mpi_${name}>)
    set_tests_properties(example_mpi_${name} PROPERTIES LABELS "example;mpi" TIMEOUT 60)
  endif()
endforeach()
