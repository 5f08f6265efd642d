# The `voxstore` Python module (pybind11): one extension module, built into build/python so that
# PYTHONPATH=build/python imports it, installed into Python3's dist-packages by cmake --install.
# On the public API only (include/voxstore/).
pybind11_add_module(voxstore_python MODULE
  array_source.cc
  call_in_background.cc
  errors.cc
  mesh_bindings.cc
  module.cc
  render_bindings.cc
  store_bindings.cc
  synth_bindings.cc
)
set_target_properties(voxstore_python PROPERTIES OUTPUT_NAME voxstore LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(voxstore_python PRIVATE voxstore_query voxstore_render voxstore_flags Python3::NumPy)

# A shared object can only link position-independent code: every static library of the project
# the module links (directly or through another) is compiled with -fPIC.
function(voxstore_make_pic target)
  get_target_property(type ${target} TYPE)
  get_target_property(imported ${target} IMPORTED)
  if(imported OR NOT (type STREQUAL "STATIC_LIBRARY" OR type STREQUAL "INTERFACE_LIBRARY"))
    return()
  endif()
  if(type STREQUAL "STATIC_LIBRARY")
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    get_target_property(deps ${target} LINK_LIBRARIES)
  else()
    get_target_property(deps ${target} INTERFACE_LINK_LIBRARIES)
  endif()
  foreach(dep IN LISTS deps)
    string(REGEX REPLACE "^\\$<BUILD_INTERFACE:(.*)>$" "\\1" dep "${dep}")
    if(TARGET ${dep})
      voxstore_make_pic(${dep})
    endif()
  endforeach()
endfunction()
voxstore_make_pic(voxstore_query)
voxstore_make_pic(voxstore_render)

# Debian's dist-packages of that Python under the install prefix (on /usr/bin/python3's sys.path
# for the prefixes /usr and /usr/local).
set(VOXSTORE_PYTHON_INSTALL_DIR "lib/python3.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "Where cmake --install puts the voxstore Python module, relative to the prefix")
install(TARGETS voxstore_python LIBRARY DESTINATION ${VOXSTORE_PYTHON_INSTALL_DIR})

if(VOXSTORE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
