// ServeState: what one `voxstore serve` process holds across connections — its open stores, the
// warm Renderers, the render pool, the limits and the counters of /api/stats.
// Thread safety: shared by every connection; its parts are thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tools/serve/render_pool.h"
#include "tools/serve/renderer_cache.h"
#include "voxstore/file_system.h"
#include "voxstore/store.h"

namespace voxstore::tools::serve {

struct ServeOptions {
  std::vector<std::string> stores;  // store directories; each is served under its base name
  std::string host = "127.0.0.1";
  uint16_t port = 8080;             // 0: any free port (tests)
  std::string token;                // empty: none asked (loopback only)
  size_t renderer_budget = size_t{256} << 20;  // block cache of each warm Renderer
  uint64_t memory_budget = uint64_t{1} << 30;  // all warm Renderers' caches together
  int max_image_side = 4096;
  int max_slice_side = 4096;
  std::chrono::milliseconds idle_timeout{15000};  // a connection that sends nothing is dropped after it
  std::chrono::milliseconds write_timeout{30000};
  size_t header_limit = 8 << 10;
  size_t body_limit = 64 << 10;
  int io_threads = 2;
  int render_workers = 1;  // each frame uses every core already
  int max_queries = 2;     // meshes being extracted at once; more get 503
  int max_connections = 256;  // open connections; more are closed at once
  FileSystem* fs = nullptr;  // where the stores are; null = DefaultFileSystem()
};

struct ServedStore {
  std::string name;
  std::unique_ptr<Store> store;
};

class ServeState {
 public:
  // Opens every store (one line naming the first that fails) and makes the spool directory of
  // the meshes being streamed.
  static Result<std::unique_ptr<ServeState>> Open(const ServeOptions& options);
  ~ServeState();  // Shutdown(), then removes the spool directory
  // Stops the render pool and waits for the query threads: after it no reply is made. Idempotent.
  void Shutdown();

  const ServeOptions& options() const { return options_; }
  const std::vector<ServedStore>& stores() const { return stores_; }
  const ServedStore* Find(std::string_view name) const;
  RendererCache& renderers() { return renderers_; }
  RenderPool& pool() { return pool_; }
  // A fresh path in the spool directory.
  std::string SpoolPath(std::string_view extension);

  std::atomic<uint64_t> requests{0}, errors{0}, dropped_frames{0}, refused_connections{0};
  std::atomic<int> connections{0};
  std::atomic<int> queries_running{0};

 private:
  explicit ServeState(const ServeOptions& options);
  ServeOptions options_;
  std::vector<ServedStore> stores_;
  RendererCache renderers_;
  RenderPool pool_;
  std::string spool_dir_;
  std::atomic<uint64_t> spooled_{0};
};

// Counts one open connection in ServeState::connections for as long as a session holds it.
class ConnectionSlot {
 public:
  explicit ConnectionSlot(ServeState& state) : state_(state) { ++state_.connections; }
  ~ConnectionSlot() { --state_.connections; }
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;

 private:
  ServeState& state_;
};

}  // namespace voxstore::tools::serve
