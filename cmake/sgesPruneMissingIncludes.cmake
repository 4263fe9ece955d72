# sges_prune_missing_includes(TARGET): drops the interface include directories of an imported TARGET that do
# not exist. Debian's mujocoTargets.cmake lists /usr/include/libqhull_r/ although libmujoco-dev does not
# install (or need) it, and CMake refuses to generate a project that uses a target with a missing path; the
# sges build and every project that finds an installed sges::mujoco both call this on mujoco::mujoco.
function(sges_prune_missing_includes target)
  get_target_property(_includes ${target} INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT _includes)
    return()
  endif()
  set(_kept "")
  foreach(_dir IN LISTS _includes)
    if(EXISTS "${_dir}" OR _dir MATCHES "^\\$<")
      list(APPEND _kept "${_dir}")
    endif()
  endforeach()
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
endfunction()
