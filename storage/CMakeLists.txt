# voxstore_base: the vocabulary of the public API (include/voxstore/: status, scalar types, volume
# shapes, progress) that every library and every user of the API builds on.
add_library(voxstore_base STATIC
  base/progress.cc
  base/scalar_type.cc
  base/volume_info.cc
)
target_include_directories(voxstore_base PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(voxstore_base PUBLIC cxx_std_20)
target_link_libraries(voxstore_base PRIVATE $<BUILD_INTERFACE:voxstore_flags>)

# voxstore_storage: file systems, volume sources, metacells, bricks, the catalog (DESIGN.md).
# Each sub-folder adds its sources to this one target with target_sources().
voxstore_library(voxstore_storage
  base/checksum.cc
  base/communicator.cc
  base/cube_grid.cc
  base/endian.cc
  base/in_process_communicator.cc
  base/parallel.cc
  file_system.cc
  memory_file_system.cc
  posix_file_system.cc
  testing_file_system.cc
)
target_link_libraries(voxstore_storage PUBLIC voxstore_base Threads::Threads
  PRIVATE Boost::iostreams ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::XXHASH)

add_subdirectory(sources)
add_subdirectory(procedural)
add_subdirectory(metacell)
add_subdirectory(store)
add_subdirectory(blocks)
