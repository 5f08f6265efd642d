#include "tools/serve/serve_state.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>
#include <thread>

namespace voxstore::tools::serve {

namespace {

// "data/head.vox/" → "head.vox"; characters outside [A-Za-z0-9._-] become '_' (names are URL segments).
std::string StoreName(std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  std::string name = path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1);
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  }
  if (name.empty() || name == "." || name == "..") name = "store";
  return name;
}

}  // namespace

ServeState::ServeState(const ServeOptions& options)
    : options_(options),
      renderers_(options.renderer_budget, options.memory_budget),
      pool_(options.render_workers) {}

Result<std::unique_ptr<ServeState>> ServeState::Open(const ServeOptions& options) {
  if (options.stores.empty()) return Status::InvalidArgument("--store: give at least one");
  std::unique_ptr<ServeState> state(new ServeState(options));
  if (!state->options_.fs) state->options_.fs = DefaultFileSystem();
  for (const std::string& path : options.stores) {
    VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<Store> store, Store::Open(path, state->options_.fs));
    std::string name = StoreName(path);
    if (state->Find(name)) return Status::InvalidArgument("--store " + path + ": a second store named " + name);
    state->stores_.push_back({std::move(name), std::move(store)});
  }
  std::error_code ec;
  std::filesystem::path spool = std::filesystem::temp_directory_path(ec);
  if (ec) spool = "/tmp";
  spool /= "voxstore-serve-" + std::to_string(::getpid()) + "-" + std::to_string(reinterpret_cast<uintptr_t>(state.get()));
  if (!std::filesystem::create_directories(spool, ec) || ec) {
    return Status::IOError("spool directory " + spool.string() + ": " + ec.message());
  }
  state->spool_dir_ = spool.string();
  return state;
}

void ServeState::Shutdown() {
  pool_.Stop();
  // Query threads hold references to this state: wait for them.
  while (queries_running.load() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

ServeState::~ServeState() {
  Shutdown();
  std::error_code ec;
  if (!spool_dir_.empty()) std::filesystem::remove_all(spool_dir_, ec);
}

const ServedStore* ServeState::Find(std::string_view name) const {
  for (const ServedStore& s : stores_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string ServeState::SpoolPath(std::string_view extension) {
  std::string path = spool_dir_;
  path += "/mesh-";
  path += std::to_string(spooled_.fetch_add(1));
  path += extension;
  return path;
}

}  // namespace voxstore::tools::serve
