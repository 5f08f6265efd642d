# Sources of voxstore_storage in storage/store: brick files, blob files, the time-step catalog.
target_sources(voxstore_storage PRIVATE
  blob_file.cc
  brick_file_reader.cc
  brick_file_writer.cc
  brick_format.cc
  catalog.cc
  catalog_json.cc
  read_buffer_pool.cc
  reader_pin.cc
  writer_directory.cc
  zstd_frame.cc
)
target_link_libraries(voxstore_storage PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)  # header-only: not a dependency of an install
