# Examples of sges::mujoco, each run as a test (label "example"); the models come from the source tree.
file(GLOB SGES_MUJOCO_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${SGES_MUJOCO_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_mujoco_${name} ${src})
  target_link_libraries(example_mujoco_${name} PRIVATE sges::mujoco sges_warnings)
  if(SGES_BUILD_TESTS)
    add_test(NAME example_mujoco_${name} COMMAND example_mujoco_${name})
    set_tests_properties(example_mujoco_${name} PROPERTIES LABELS "example;mujoco" TIMEOUT 120
                         ENVIRONMENT SGES_MODEL_DIR=${sges_SOURCE_DIR}/models)
  endif()
endforeach()
