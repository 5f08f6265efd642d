# Sources of voxstore_storage in storage/metacell (target_sources(voxstore_storage PRIVATE ...)).
