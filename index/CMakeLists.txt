# voxstore_index (DESIGN.md): may link only voxstore_storage.
# The target is declared here once the folder has sources:
#   voxstore_library(voxstore_index a.cc b.cc ...)
#   target_link_libraries(voxstore_index PUBLIC voxstore_storage)
