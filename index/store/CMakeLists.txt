# The Store of the public API (voxstore/store.h) and its opaque Step.
target_sources(voxstore_index PRIVATE
  store.cc
  store_step.cc
)
