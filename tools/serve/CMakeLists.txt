# `voxstore serve` (HTTP + WebSocket on Boost.Beast, header-only) and its page, embedded at build
# time: embed_assets.cmake turns page/ into assets.cc. Part of voxstore_tools.
set(page_files index.html app.js style.css)
set(page_paths ${page_files})
list(TRANSFORM page_paths PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/page/")
list(JOIN page_files "," page_list)  # a ';' would split the command's argument
set(assets_cc "${CMAKE_CURRENT_BINARY_DIR}/assets.cc")
add_custom_command(OUTPUT "${assets_cc}"
  COMMAND ${CMAKE_COMMAND} "-DDIR=${CMAKE_CURRENT_SOURCE_DIR}/page" "-DFILES=${page_list}" "-DOUT=${assets_cc}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  VERBATIM
  DEPENDS ${page_paths} "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  COMMENT "Embedding the serve page")
# The command's output belongs to this directory; voxstore_tools (tools/) waits for it.
add_custom_target(voxstore_serve_assets DEPENDS "${assets_cc}")
add_dependencies(voxstore_tools voxstore_serve_assets)
set_source_files_properties("${assets_cc}" TARGET_DIRECTORY voxstore_tools PROPERTIES GENERATED TRUE)
target_sources(voxstore_tools PRIVATE
  api_handlers.cc
  http_request.cc
  image_encoding.cc
  render_pool.cc
  render_request.cc
  renderer_cache.cc
  router.cc
  serve_command.cc
  serve_state.cc
  server.cc
  session.cc
  token.cc
  url.cc
  websocket_session.cc
  "${assets_cc}")
# JPEG for interactive frames where libjpeg-turbo is installed (libturbojpeg0-dev); PNG otherwise.
pkg_check_modules(TURBOJPEG IMPORTED_TARGET libturbojpeg)
if(TURBOJPEG_FOUND)
  target_link_libraries(voxstore_tools PRIVATE PkgConfig::TURBOJPEG)
endif()
set_source_files_properties(image_encoding.cc TARGET_DIRECTORY voxstore_tools PROPERTIES
  COMPILE_DEFINITIONS "VOXSTORE_HAVE_TURBOJPEG=$<BOOL:${TURBOJPEG_FOUND}>")
# GCC warns that ThreadSanitizer does not see Asio's atomic_thread_fence (std_fenced_block); Asio's
# scheduler hands handlers between threads under a mutex too, which TSan does see.
if(VOXSTORE_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(voxstore_tools PRIVATE -Wno-tsan)
endif()
