# Sources of voxstore_storage in storage/sources (target_sources(voxstore_storage PRIVATE ...)).
