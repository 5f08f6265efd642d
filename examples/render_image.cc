// Renders a stored time step: an isosurface and a direct volume rendering from the far view of
// dissertation §5.6, with one Renderer whose block cache the second frame reuses.
// Usage: render_image STORE_DIR TIMESTEP ISOVALUE OUT_PREFIX — writes OUT_PREFIX-iso.png and
// OUT_PREFIX-dvr.exr and prints each frame's time and reads; exits non-zero on any failure.
#include <voxstore/camera.h>
#include <voxstore/image.h>
#include <voxstore/render.h>
#include <voxstore/store.h>

#include <cmath>
#include <iostream>
#include <string>

namespace {

int Fail(const voxstore::Status& status) {
  std::cerr << "render_image: " << status.message() << "\n";
  return 1;
}

void Report(const char* what, const voxstore::FrameStats& s) {
  std::cout << what << ": " << s.width << "x" << s.height << " in " << s.total_seconds << " s, " << s.rays
            << " rays, " << s.cache.misses + s.cache.prefetched << " blocks read\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: render_image STORE_DIR TIMESTEP ISOVALUE OUT_PREFIX\n";
    return 2;
  }
  auto store = voxstore::Store::Open(argv[1]);
  if (!store.ok()) return Fail(store.status());
  auto step = (*store)->OpenStep(std::stoll(argv[2]));
  if (!step.ok()) return Fail(step.status());
  auto renderer = voxstore::Renderer::Open(*step, {.memory_budget = 256 << 20});
  if (!renderer.ok()) return Fail(renderer.status());

  const voxstore::Camera camera =
      voxstore::MakeViewCamera(voxstore::ViewKind::kFar, 60, 30, (*step)->info().dims, 256, 256);
  auto iso = (*renderer)->RenderIsosurface(camera, {.iso = std::stod(argv[3])});
  if (!iso.ok()) return Fail(iso.status());
  Report("isosurface", iso->stats);
  size_t hits = 0;
  for (float z : iso->image.depth) hits += std::isfinite(z);
  if (hits == 0) return Fail(voxstore::Status::Corruption("the isosurface hits no pixel"));

  // A 1D ramp: transparent below the isovalue, opaque white above it.
  const std::string ramp = R"({"type":"1d","points":[[)" + std::string(argv[3]) + R"(,1,1,1,0],[255,1,1,1,0.5]]})";
  auto tf = voxstore::TransferFunction::FromJson(ramp, "ramp");
  if (!tf.ok()) return Fail(tf.status());
  auto dvr = (*renderer)->RenderDvr(camera, *tf, {});
  if (!dvr.ok()) return Fail(dvr.status());
  Report("dvr", dvr->stats);

  const std::string prefix = argv[4];
  voxstore::FileSystem* fs = voxstore::DefaultFileSystem();
  if (auto s = voxstore::WriteImage(fs, prefix + "-iso.png", iso->image); !s.ok()) return Fail(s);
  if (auto s = voxstore::WriteImage(fs, prefix + "-dvr.exr", dvr->image); !s.ok()) return Fail(s);
  std::cout << "wrote " << prefix << "-iso.png and " << prefix << "-dvr.exr\n";
  return 0;
}
