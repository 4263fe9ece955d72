# Tests of sges::mujoco (label "mujoco"). The models come from the source tree.
file(GLOB SGES_MUJOCO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(sges_mujoco_tests ${SGES_MUJOCO_TESTS})
target_link_libraries(sges_mujoco_tests PRIVATE sges::mujoco GTest::gtest GTest::gtest_main sges_warnings)
gtest_discover_tests(sges_mujoco_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS mujoco ENVIRONMENT SGES_MODEL_DIR=${sges_SOURCE_DIR}/models)
# The end-to-end check of `sges train --preset paper` against the library runs the command line.
target_compile_definitions(sges_mujoco_tests PRIVATE SGES_CLI_PATH="$<TARGET_FILE:sges_cli>")
target_include_directories(sges_mujoco_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
