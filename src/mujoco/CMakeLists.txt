# sges::mujoco: the Gym v2 MuJoCo tasks on Debian's MuJoCo 2.2.2.
file(GLOB SGES_MUJOCO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)

include(${PROJECT_SOURCE_DIR}/cmake/sgesPruneMissingIncludes.cmake)
sges_prune_missing_includes(mujoco::mujoco)

add_library(sges_mujoco ${SGES_MUJOCO_SOURCES})
add_library(sges::mujoco ALIAS sges_mujoco)
set_target_properties(sges_mujoco PROPERTIES EXPORT_NAME mujoco POSITION_INDEPENDENT_CODE ON)
target_link_libraries(sges_mujoco PUBLIC sges::sges mujoco::mujoco PRIVATE $<BUILD_INTERFACE:sges_warnings>)
# reward.cc writes out which products are fused and which are rounded (see there): the compiler must not fuse more.
set_source_files_properties(reward.cc PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-ffp-contract=off>)
