# Span-space partitioning across p ranks (§4.4.1) and the on-disk layout of a partitioned store.
target_sources(voxstore_index PRIVATE
  partition_layout.cc
  span_space_striping.cc
)
target_link_libraries(voxstore_index PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)  # header-only: not a dependency of an install
