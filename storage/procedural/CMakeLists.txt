# Sources of voxstore_storage in storage/procedural (target_sources(voxstore_storage PRIVATE ...)).
target_sources(voxstore_storage PRIVATE
  field_source.cc
  lattice_noise.cc
  marschner_lobb_source.cc
  noise_source.cc
  procedural_source.cc
  rmi_interface.cc
  rmi_source.cc
  sphere_source.cc
)
