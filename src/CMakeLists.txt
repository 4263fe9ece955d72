# The core library: everything under src/ except the optional mujoco/ and mpi/ parts.
file(GLOB_RECURSE SGES_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER SGES_CORE_SOURCES EXCLUDE REGEX "/src/(mujoco|mpi)/")

add_library(sges ${SGES_CORE_SOURCES})
add_library(sges::sges ALIAS sges)
set_target_properties(sges PROPERTIES EXPORT_NAME sges POSITION_INDEPENDENT_CODE ON)
target_compile_features(sges PUBLIC cxx_std_20)
# internal/ holds the headers that the library shares with the project's own targets (the command line, the
# experiments, tests and benchmarks: atomic writes, JSON integers, binary exponents, the rank-one eigen-solver,
# the tall product kernel) but does not install; src/ holds those only the library itself includes
# (core/enum_names.h).
target_include_directories(sges PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/internal>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(sges PRIVATE ${RANDOM123_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sges PUBLIC Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json
                           PRIVATE $<BUILD_INTERFACE:sges_warnings>)
# Eigen's layout and allocation depend on the instruction set (with AVX-512 it aligns its heap blocks to 64
# bytes by hand, and frees them accordingly): code that passes Eigen objects to or from sges, a consumer of
# the installed package included, must be compiled for the same one, so -march=native is part of the
# interface (without it, examples/minimize_sphere.cc built against an installed native sges aborted with
# "double free or corruption").
if(SGES_NATIVE)
  target_compile_options(sges PUBLIC -march=native)
endif()
set(SGES_EXPORTED_TARGETS sges)

if(SGES_HAS_MUJOCO AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/CMakeLists.txt)
  add_subdirectory(mujoco)
  list(APPEND SGES_EXPORTED_TARGETS sges_mujoco)
endif()
if(SGES_HAS_MPI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/CMakeLists.txt)
  add_subdirectory(mpi)
  list(APPEND SGES_EXPORTED_TARGETS sges_mpi)
endif()

if(SGES_ENABLE_INSTALL)
  install(TARGETS ${SGES_EXPORTED_TARGETS} EXPORT sgesTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
