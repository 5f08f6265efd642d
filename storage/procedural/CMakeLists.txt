# Sources of voxstore_storage in storage/procedural (target_sources(voxstore_storage PRIVATE ...)).
