// The server's request handling (tools/serve/): the input is the bytes a client sends, parsed by
// Beast with the server's limits (http_request.h, as session.cc parses a connection) and routed
// by Route against a server state over a 12³ store on an in-memory file system. Every request
// must get exactly one reply, a 4xx/5xx one with a JSON {"error"} body.
#include <boost/beast/core.hpp>
#include <chrono>
#include <future>
#include <thread>
#include <nlohmann/json.hpp>

#include "tests/fuzz/fuzz_support.h"
#include "tools/serve/http_request.h"
#include "tools/serve/router.h"
#include "voxstore/store.h"

namespace voxstore::fuzz {
namespace {

using tools::serve::ServeState;

ServeState& State() {
  static std::unique_ptr<FileSystem> fs = NewMemoryFileSystem();
  static std::unique_ptr<ServeState> state = [] {
    std::vector<uint8_t> samples(12 * 12 * 12);
    for (size_t i = 0; i < samples.size(); ++i) samples[i] = static_cast<uint8_t>((i * 37) % 251);
    auto store = Store::Create("s", fs.get());
    auto source = NewBorrowedVolumeSource(VolumeInfo{.dims = {12, 12, 12}}, samples.data(), "fuzz");
    if (!store.ok() || !(*store)->Ingest(0, source.get(), IngestOptions{.threads = 1}).ok()) __builtin_trap();
    tools::serve::ServeOptions o;
    o.stores = {"s"};
    o.fs = fs.get();
    o.max_image_side = 32;  // renders stay cheap
    o.max_slice_side = 32;
    auto opened = ServeState::Open(o);
    if (!opened.ok()) __builtin_trap();
    return std::move(*opened);
  }();
  return *state;
}

void FuzzOne(std::string_view input) {
  ServeState& state = State();
  tools::serve::HttpRequestParser parser;
  tools::serve::BoundParser(parser, state.options());
  boost::beast::error_code ec;
  parser.eager(true);
  size_t used = parser.put(boost::asio::buffer(input.data(), input.size()), ec);
  if (!ec && !parser.is_done()) parser.put_eof(ec);
  (void)used;
  if (ec || !parser.is_done()) return;
  tools::serve::HttpRequest request = parser.release();
  std::promise<tools::serve::ApiResponse> replied;
  tools::serve::Route(tools::serve::ToApiRequest(request, 1), state,
                      [&replied](tools::serve::ApiResponse r) { replied.set_value(std::move(r)); });
  auto future = replied.get_future();
  if (future.wait_for(std::chrono::seconds(20)) != std::future_status::ready) __builtin_trap();
  const tools::serve::ApiResponse r = future.get();
  if (r.status >= 400) {
    const nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
    if (!j.is_object() || !j.contains("error") || !j["error"].is_string()) __builtin_trap();
  }
  if (!r.file.empty()) std::remove(r.file.c_str());  // a mesh's spool file, which the session would stream
  // A mesh's thread replies before it lets go of what it holds: the input ends when it has, so that
  // nothing allocated for this input is still held when the next begins (libFuzzer's leak check).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (state.queries_running.load() != 0) {
    if (std::chrono::steady_clock::now() > deadline) __builtin_trap();
    std::this_thread::yield();
  }
}

}  // namespace
}  // namespace voxstore::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  voxstore::fuzz::FuzzOne(voxstore::fuzz::AsText(data, size));
  return 0;
}
