# Sort-last compositing over the Communicator seam (part of voxstore_render).
target_sources(voxstore_render PRIVATE binary_swap.cc)
