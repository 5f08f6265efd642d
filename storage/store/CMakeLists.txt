# Sources of voxstore_storage in storage/store (target_sources(voxstore_storage PRIVATE ...)).
