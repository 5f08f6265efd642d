# voxstore_storage: file systems, volume sources, metacells, bricks, the catalog (DESIGN.md).
# Each sub-folder adds its sources to this one target with target_sources().
voxstore_library(voxstore_storage
  base/checksum.cc
  base/communicator.cc
  base/cube_grid.cc
  base/endian.cc
  base/in_process_communicator.cc
  base/parallel.cc
  base/progress.cc
  base/scalar_type.cc
  base/volume_info.cc
  file_system.cc
  memory_file_system.cc
  posix_file_system.cc
  testing_file_system.cc
)
target_link_libraries(voxstore_storage PUBLIC Threads::Threads
  PRIVATE Boost::iostreams ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::XXHASH)

add_subdirectory(sources)
add_subdirectory(procedural)
add_subdirectory(metacell)
add_subdirectory(store)
add_subdirectory(blocks)
