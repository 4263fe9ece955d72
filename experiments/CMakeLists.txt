# The experiment harness (the paper's black-box study behind `sges compare`): a static library on top of
# sges::sges that the command line links. It is not installed: the installed package is the core library,
# and the harness reaches users as `sges compare`.
file(GLOB SGES_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(sges_experiments STATIC ${SGES_EXPERIMENTS_SOURCES})
target_include_directories(sges_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(sges_experiments PUBLIC sges::sges PRIVATE sges_warnings)
add_dependencies(sges_experiments sges_git_commit)  # compare.json and the report record the commit
