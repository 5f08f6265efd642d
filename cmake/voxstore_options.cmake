# Compiler flags shared by every voxstore target, applied through voxstore_flags.
add_library(voxstore_flags INTERFACE)
target_compile_options(voxstore_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)
if(VOXSTORE_WARNINGS_AS_ERRORS)
  target_compile_options(voxstore_flags INTERFACE -Werror)
endif()
if(VOXSTORE_SANITIZE)
  target_compile_options(voxstore_flags INTERFACE -fsanitize=${VOXSTORE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(voxstore_flags INTERFACE -fsanitize=${VOXSTORE_SANITIZE})
endif()

# voxstore_library(NAME SOURCES...): one static library per folder. The repo top is the include root
# of the internal headers in the build tree only: an install has include/voxstore/ (from voxstore_base).
# voxstore_flags reaches the project's own targets but is left out of the exported usage requirements.
function(voxstore_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(${name} PUBLIC voxstore_base $<BUILD_INTERFACE:voxstore_flags>)
endfunction()
