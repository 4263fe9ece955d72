# The Python package sges: the extension sges._sges, built into build/python/sges/ beside copies of the
# package's .py files, so that PYTHONPATH=build/python imports it in place.
if(NOT Python3_FOUND)
  message(FATAL_ERROR "SGES_BUILD_PYTHON: no Python interpreter with its headers was found "
                      "(Python3_EXECUTABLE=${Python3_EXECUTABLE}); on Debian: apt-get install python3-dev")
endif()
find_package(Python3 QUIET COMPONENTS NumPy)
if(NOT Python3_NumPy_FOUND)
  message(FATAL_ERROR "SGES_BUILD_PYTHON: the interpreter ${Python3_EXECUTABLE} cannot import numpy. Install it "
                      "for that interpreter (Debian: apt-get install python3-numpy, for /usr/bin/python3), or "
                      "name one that has it with -DPython3_EXECUTABLE=/usr/bin/python3 (a pyenv or conda python3 "
                      "does not see Debian's packages), or turn the module off with -DSGES_BUILD_PYTHON=OFF.")
endif()
if(NOT pybind11_FOUND)
  find_package(pybind11 CONFIG REQUIRED)
endif()

set(SGES_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE PATH "Where the in-place Python package is built")
pybind11_add_module(sges_python MODULE src/module.cc src/common.cc src/strategies.cc src/minimize.cc src/rl.cc)
set_target_properties(sges_python PROPERTIES OUTPUT_NAME _sges LIBRARY_OUTPUT_DIRECTORY ${SGES_PYTHON_DIR}/sges)
target_link_libraries(sges_python PRIVATE sges::sges sges_warnings)
if(TARGET sges_mujoco)
  target_link_libraries(sges_python PRIVATE sges_mujoco)
endif()

# The package's Python files, copied beside the module whenever they change.
file(GLOB SGES_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sges/*.py)
set(_copied "")
foreach(_file ${SGES_PYTHON_FILES})
  get_filename_component(_name ${_file} NAME)
  add_custom_command(OUTPUT ${SGES_PYTHON_DIR}/sges/${_name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_file} ${SGES_PYTHON_DIR}/sges/${_name}
                     DEPENDS ${_file})
  list(APPEND _copied ${SGES_PYTHON_DIR}/sges/${_name})
endforeach()
add_custom_target(sges_python_files ALL DEPENDS ${_copied})
add_dependencies(sges_python sges_python_files)
