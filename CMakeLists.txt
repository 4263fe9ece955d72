cmake_minimum_required(VERSION 3.21)
project(sges VERSION 0.1.0 LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL)
  set(SGES_TOP_LEVEL ON)
else()
  set(SGES_TOP_LEVEL OFF)
endif()

option(SGES_BUILD_TESTS "Build the GoogleTest suite" ${SGES_TOP_LEVEL})
option(SGES_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${SGES_TOP_LEVEL})
option(SGES_BUILD_EXAMPLES "Build the examples" ${SGES_TOP_LEVEL})
option(SGES_BUILD_APPS "Build the sges command line" ${SGES_TOP_LEVEL})
option(SGES_WITH_MUJOCO "Build sges::mujoco when MuJoCo is found" ON)
option(SGES_WITH_MPI "Build sges::mpi when MPI is found" ON)
option(SGES_ENABLE_INSTALL "Generate the install rules" ON)
option(SGES_NATIVE "Compile for this machine's instruction set (-march=native)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(SGES_CCACHE ccache)
if(SGES_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SGES_CCACHE})
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warnings only for our own build, never for consumers.
add_library(sges_warnings INTERFACE)
target_compile_options(sges_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(SGES_NATIVE)  # -march=native itself is in sges's interface (src/CMakeLists.txt)
  target_compile_options(sges_warnings INTERFACE -Wno-maybe-uninitialized)
endif()

# The commit recorded in every run's config is taken at build time, not at configure time.
set(SGES_GIT_COMMIT_HEADER ${PROJECT_BINARY_DIR}/generated/sges_git_commit.h)
add_custom_target(sges_git_commit ALL
                  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${SGES_GIT_COMMIT_HEADER}
                          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
                  BYPRODUCTS ${SGES_GIT_COMMIT_HEADER})

set(SGES_HAS_MUJOCO 0)
if(SGES_WITH_MUJOCO)
  find_package(mujoco QUIET)
  if(mujoco_FOUND)
    set(SGES_HAS_MUJOCO 1)
  endif()
endif()
set(SGES_HAS_MPI 0)
if(SGES_WITH_MPI)
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(SGES_HAS_MPI 1)
  endif()
endif()
# How the tests and the MPI examples start ranks (empty if there is no launcher). Open MPI refuses to run as
# root without --allow-run-as-root; --oversubscribe lets 2 ranks share 1 core.
set(SGES_MPI_RUN "")
if(SGES_HAS_MPI)
  find_program(SGES_MPIEXEC NAMES mpiexec mpirun HINTS ${MPIEXEC_EXECUTABLE})
  if(SGES_MPIEXEC)
    execute_process(COMMAND ${SGES_MPIEXEC} --version OUTPUT_VARIABLE _sges_mpiexec_version ERROR_QUIET)
    set(SGES_MPI_RUN ${SGES_MPIEXEC})
    if(_sges_mpiexec_version MATCHES "Open MPI|OpenRTE")
      list(APPEND SGES_MPI_RUN --allow-run-as-root --oversubscribe)
    endif()
  endif()
endif()

# The Python package (python/): pybind11 over the library, built when pybind11 is found. Python is Debian's
# /usr/bin/python3 unless Python3_EXECUTABLE names another: a pyenv or conda python3 first on PATH does not see
# Debian's numpy and pybind11.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
set(_sges_python_default OFF)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    set(_sges_python_default ON)
  endif()
endif()
option(SGES_BUILD_PYTHON "Build the Python module (needs pybind11 and numpy)" ${_sges_python_default})

set(SGES_MODEL_DIR_SOURCE ${PROJECT_SOURCE_DIR}/models)
set(SGES_MODEL_DIR_INSTALL ${CMAKE_INSTALL_FULL_DATADIR}/sges/models)
configure_file(cmake/config.h.in ${PROJECT_BINARY_DIR}/include/sges/config.h @ONLY)

add_subdirectory(src)
if(SGES_BUILD_APPS)
  add_subdirectory(experiments)
  add_subdirectory(apps/sges)
endif()
if(SGES_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SGES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SGES_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SGES_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(SGES_ENABLE_INSTALL)
  install(DIRECTORY include/sges DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES ${PROJECT_BINARY_DIR}/include/sges/config.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sges)
  install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sges/models FILES_MATCHING PATTERN "*.xml")
  install(EXPORT sgesTargets NAMESPACE sges:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sges)
  configure_package_config_file(cmake/sgesConfig.cmake.in ${PROJECT_BINARY_DIR}/sgesConfig.cmake
                                INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sges)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/sgesConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/sgesConfig.cmake ${PROJECT_BINARY_DIR}/sgesConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/sgesPruneMissingIncludes.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sges)
endif()
