# A project of a library user's: finds the installed sges and builds examples/ against it, with no flags of
# its own (scripts/check_install.sh configures it against a fresh install and runs what it builds).
cmake_minimum_required(VERSION 3.16)
project(sges_consumer CXX)
set(SGES_EXAMPLES "" CACHE PATH "The examples/ directory of the sges sources")
set(SGES_COMPONENTS "" CACHE STRING "Components the install must have (mujoco, mpi)")
find_package(sges REQUIRED COMPONENTS ${SGES_COMPONENTS})

add_executable(consumer_minimize ${SGES_EXAMPLES}/minimize_sphere.cc)
target_link_libraries(consumer_minimize PRIVATE sges::sges)
if("mujoco" IN_LIST SGES_COMPONENTS)
  add_executable(consumer_train ${SGES_EXAMPLES}/mujoco/train_swimmer.cc)
  target_link_libraries(consumer_train PRIVATE sges::mujoco)
endif()
if("mpi" IN_LIST SGES_COMPONENTS)
  add_executable(consumer_ranks ${SGES_EXAMPLES}/mpi/minimize_on_ranks.cc)
  target_link_libraries(consumer_ranks PRIVATE sges::mpi)
endif()
