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

# voxstore_library(NAME SOURCES...): one static library per folder, include root at the repo top.
function(voxstore_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC voxstore_base voxstore_flags)
endfunction()
