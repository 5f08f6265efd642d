# Sources of voxstore_storage in storage/sources (target_sources(voxstore_storage PRIVATE ...)).
target_sources(voxstore_storage PRIVATE
  data_stream.cc
  header_text.cc
  inflate_decoder.cc
  metaimage_source.cc
  nrrd_source.cc
  open_volume_source.cc
  raw_source.cc
  slice_stack_source.cc
  stream_volume_source.cc
  zstd_decoder.cc
)
