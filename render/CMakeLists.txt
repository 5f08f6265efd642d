# voxstore_render (DESIGN.md): may link only voxstore_index voxstore_storage.
# The target is declared here once the folder has sources:
#   voxstore_library(voxstore_render a.cc b.cc ...)
#   target_link_libraries(voxstore_render PUBLIC voxstore_index voxstore_storage)
