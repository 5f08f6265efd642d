# The software z-buffer rasterizer (part of voxstore_render).
target_sources(voxstore_render PRIVATE rasterizer.cc)
