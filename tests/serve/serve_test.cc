// `voxstore serve` (tools/serve/) end to end: a Beast client on loopback against a server started
// in-process on an ephemeral port, over a two-step store of a synthetic uint8 volume ingested on an
// in-memory file system. Every endpoint's answer is checked against an independent reference:
// images against `voxstore render` run on the same store, the histogram against a count over the
// volume, the PLY against `voxstore query --out`, describe against `info --json`, slices against
// the volume's own samples. Then bad requests, tokens and a silent client.
#include <gtest/gtest.h>

#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tests/serve/serve_client.h"
#include "tools/command.h"
#include "tools/serve/image_encoding.h"
#include "tools/serve/server.h"
#include "voxstore/image.h"
#include "voxstore/store.h"

namespace voxstore {
namespace {

using namespace serve_test;
using nlohmann::json;

constexpr Dims kDims{32, 28, 24};

// A ball of values falling off from 255 at its centre; its radius grows with t.
std::vector<uint8_t> Volume(int t) {
  std::vector<uint8_t> v(static_cast<size_t>(kDims.Voxels()));
  const double r = 9.0 + 2.0 * t;
  size_t i = 0;
  for (int64_t z = 0; z < kDims.z; ++z) {
    for (int64_t y = 0; y < kDims.y; ++y) {
      for (int64_t x = 0; x < kDims.x; ++x) {
        const double d = std::sqrt((x - 15.5) * (x - 15.5) + (y - 13.0) * (y - 13.0) + (z - 11.5) * (z - 11.5));
        v[i++] = static_cast<uint8_t>(std::lround(255.0 * std::max(0.0, 1.0 - d / (2 * r)) + (x % 5)));
      }
    }
  }
  return v;
}

class ServeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs_ = NewMemoryFileSystem().release();
    auto store = Store::Create("vol", fs_);
    ASSERT_TRUE(store.ok());
    for (int t = 0; t < 2; ++t) {
      const std::vector<uint8_t> samples = Volume(t);
      auto source = NewBorrowedVolumeSource(VolumeInfo{.dims = kDims}, samples.data(), "ball");
      ASSERT_TRUE((*store)->Ingest(t, source.get(), IngestOptions{}).ok());
    }
    server_ = StartServer({}).release();
    ASSERT_NE(server_, nullptr);
  }
  static void TearDownTestSuite() {
    delete server_;
    delete fs_;
  }

  static std::unique_ptr<tools::serve::Server> StartServer(const std::string& token, const std::string& host = "127.0.0.1") {
    tools::serve::ServeOptions o;
    o.stores = {"vol"};
    o.port = 0;
    o.host = host;
    o.token = token;
    o.fs = fs_;
    o.idle_timeout = std::chrono::milliseconds(1000);
    o.renderer_budget = 16 << 20;
    o.memory_budget = 64 << 20;
    auto server = tools::serve::Server::Start(o);
    EXPECT_TRUE(server.ok()) << server.status().message();
    return server.ok() ? std::move(*server) : nullptr;
  }

  // `voxstore <args>` in-process on the test's file system; its stdout.
  static std::string Voxstore(const std::vector<std::string>& args) {
    std::ostringstream out, err;
    tools::CommandContext ctx{fs_, out, err};
    EXPECT_EQ(tools::RunVoxstore(args, ctx), 0) << err.str();
    return out.str();
  }
  static std::string ReadFile(const std::string& path) {
    auto text = ReadFileToString(fs_, path);
    EXPECT_TRUE(text.ok()) << text.status().message();
    return text.ok() ? *text : std::string();
  }

  static uint16_t port() { return server_->port(); }
  static void ExpectError(const Reply& r, unsigned status) {
    EXPECT_EQ(r.status, status) << r.body;
    const json j = json::parse(r.body, nullptr, false);
    ASSERT_TRUE(j.is_object()) << r.body;
    EXPECT_TRUE(j["error"].is_string());
    EXPECT_EQ(r.body.find('\n'), std::string::npos);
  }
  // The server still answers another client.
  static void ExpectServing() { EXPECT_EQ(Get(port(), "/api/stores").status, 200u); }

  static FileSystem* fs_;
  static tools::serve::Server* server_;
};

FileSystem* ServeTest::fs_ = nullptr;
tools::serve::Server* ServeTest::server_ = nullptr;

TEST_F(ServeTest, ListsStoresAndSteps) {
  const Reply r = Get(port(), "/api/stores");
  ASSERT_EQ(r.status, 200u) << r.body;
  const json j = json::parse(r.body);
  ASSERT_EQ(j["stores"].size(), 1u);
  EXPECT_EQ(j["stores"][0]["name"], "vol");
  EXPECT_EQ(j["stores"][0]["timesteps"], json::array({0, 1}));
  EXPECT_EQ(j["stores"][0]["dims"], json::array({32, 28, 24}));
  EXPECT_EQ(j["stores"][0]["type"], "uint8");
  EXPECT_FALSE(j["presets"].empty());
}

TEST_F(ServeTest, DescribeHasTheKeysOfInfoJson) {
  const json info = json::parse(Voxstore({"info", "--store", "vol", "--timestep", "1", "--json"}));
  const Reply r = Get(port(), "/api/stores/vol/steps/1");
  ASSERT_EQ(r.status, 200u) << r.body;
  const json j = json::parse(r.body);
  for (const auto& [key, value] : info.items()) EXPECT_EQ(j[key], value) << key;
}

TEST_F(ServeTest, HistogramCountsEveryVoxelOnce) {
  for (int t = 0; t < 2; ++t) {
    std::vector<uint64_t> expected(256, 0);
    for (uint8_t v : Volume(t)) ++expected[v];
    const Reply r = Get(port(), "/api/stores/vol/steps/" + std::to_string(t) + "/histogram");
    ASSERT_EQ(r.status, 200u) << r.body;
    EXPECT_EQ(json::parse(r.body)["counts"].get<std::vector<uint64_t>>(), expected) << "t=" << t;
  }
}

TEST_F(ServeTest, IsosurfaceFrameEqualsVoxstoreRender) {
  Voxstore({"render", "--store", "vol", "--timestep", "1", "--iso", "120", "--view", "far", "--phi", "60", "--theta",
            "30", "--size", "96x80", "--out", "iso.png"});
  const Reply r = Post(port(), "/api/stores/vol/steps/1/render",
                       R"({"iso": 120, "view": "far", "phi": 60, "theta": 30, "width": 96, "height": 80, "format": "png"})");
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_EQ(r.header("Content-Type"), "image/png");
  EXPECT_TRUE(r.body == ReadFile("iso.png"));
  const json stats = json::parse(r.header("X-Voxstore-Stats"));
  EXPECT_EQ(stats["mode"], "iso");
  EXPECT_GT(stats["rays"].get<int64_t>(), 0);
  EXPECT_TRUE(stats["seconds"].contains("encode"));
}

TEST_F(ServeTest, DvrFrameWithCameraEqualsVoxstoreRender) {
  const std::string camera = R"({"eye":[80,-40,60],"center":[15.5,13.5,11.5],"up":[0,0,1],"fovy_deg":35,"width":64,"height":64})";
  ASSERT_TRUE(WriteFileAtomically(fs_, "camera.json", camera).ok());
  Voxstore({"render", "--store", "vol", "--timestep", "0", "--mode", "dvr", "--tf", "preset:rmi", "--camera",
            "camera.json", "--out", "dvr.png"});
  const Reply r = Post(port(), "/api/stores/vol/steps/0/render",
                       R"({"mode": "dvr", "tf": "rmi", "format": "png", "camera": )" + camera + "}");
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(r.body == ReadFile("dvr.png"));
}

TEST_F(ServeTest, JpegAndExrFormats) {
  const std::string request = R"({"iso": 120, "width": 200, "height": 150)";
  const Reply exr = Post(port(), "/api/stores/vol/steps/0/render", request + R"(, "format": "exr"})");
  ASSERT_EQ(exr.status, 200u) << exr.body;
  EXPECT_EQ(exr.body.substr(0, 4), std::string("\x76\x2f\x31\x01", 4));
  const Reply jpeg = Post(port(), "/api/stores/vol/steps/0/render", request + R"(, "format": "jpeg"})");
  const Reply automatic = Post(port(), "/api/stores/vol/steps/0/render", request + "}");
  if (!tools::serve::HaveJpeg()) {  // built without libjpeg-turbo
    ExpectError(jpeg, 400);
    EXPECT_EQ(automatic.header("Content-Type"), "image/png");
    return;
  }
  ASSERT_EQ(jpeg.status, 200u) << jpeg.body;
  EXPECT_EQ(jpeg.header("Content-Type"), "image/jpeg");
  EXPECT_EQ(jpeg.body.substr(0, 2), "\xff\xd8");
  EXPECT_EQ(automatic.header("Content-Type"), "image/jpeg");  // more than 128² pixels
  const Reply small = Post(port(), "/api/stores/vol/steps/0/render", R"({"iso": 120, "width": 100, "height": 100})");
  EXPECT_EQ(small.header("Content-Type"), "image/png");
}

TEST_F(ServeTest, QueryStreamsTheBytesOfVoxstoreQuery) {
  Voxstore({"query", "--store", "vol", "--timestep", "1", "--iso", "100.5", "--out", "mesh.ply"});
  const Reply r = Get(port(), "/api/stores/vol/steps/1/query?iso=100.5");
  ASSERT_EQ(r.status, 200u) << r.body;
  const std::string expected = ReadFile("mesh.ply");
  EXPECT_GT(expected.size(), 1000u);
  EXPECT_TRUE(r.body == expected);
  const Reply normals = Get(port(), "/api/stores/vol/steps/1/query?iso=100.5&normals=1");
  Voxstore({"query", "--store", "vol", "--timestep", "1", "--iso", "100.5", "--normals", "--out", "normals.ply"});
  EXPECT_TRUE(normals.body == ReadFile("normals.ply"));
}

TEST_F(ServeTest, SliceIsTheVolumesSamplesInGrey) {
  const std::vector<uint8_t> v = Volume(0);
  // z = 5 over [lo, hi] = [10, 210]: row j is y = j.
  Image expected(32, 28);
  for (int y = 0; y < 28; ++y) {
    for (int x = 0; x < 32; ++x) {
      const double s = v[static_cast<size_t>((5 * 28 + y) * 32 + x)];
      float* px = &expected.rgba[expected.Index(x, y) * 4];
      px[0] = px[1] = px[2] = static_cast<float>(std::clamp((s - 10) / 200, 0.0, 1.0));
      px[3] = 1;
    }
  }
  const Reply r = Get(port(), "/api/stores/vol/steps/0/slice?axis=z&index=5&lo=10&hi=210");
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(r.body == *EncodePng(expected));
  // An x slice: width y, height z with z upwards.
  Image side(28, 24);
  for (int z = 0; z < 24; ++z) {
    for (int y = 0; y < 28; ++y) {
      const double s = v[static_cast<size_t>((z * 28 + y) * 32 + 7)];
      float* px = &side.rgba[side.Index(y, 23 - z) * 4];
      px[0] = px[1] = px[2] = static_cast<float>(std::clamp((s - 10) / 200, 0.0, 1.0));
      px[3] = 1;
    }
  }
  const Reply x = Get(port(), "/api/stores/vol/steps/0/slice?axis=x&index=7&lo=10&hi=210");
  EXPECT_TRUE(x.body == *EncodePng(side));
  ExpectError(Get(port(), "/api/stores/vol/steps/0/slice?axis=z&index=24"), 400);
  ExpectError(Get(port(), "/api/stores/vol/steps/0/slice?axis=w"), 400);
}

TEST_F(ServeTest, PageIsEmbedded) {
  const Reply r = Get(port(), "/");
  ASSERT_EQ(r.status, 200u);
  EXPECT_EQ(r.header("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(r.body.find("app.js"), std::string::npos);
  EXPECT_EQ(Get(port(), "/app.js").status, 200u);
  EXPECT_EQ(Get(port(), "/style.css").status, 200u);
}

// Rapid camera updates over the WebSocket: the newest frame always comes back, and frames that a
// newer update superseded are dropped (counted in /api/stats).
TEST_F(ServeTest, RapidUpdatesSupersedeFrames) {
  namespace websocket = beast::websocket;
  const uint64_t before = json::parse(Get(port(), "/api/stats").body)["superseded"].get<uint64_t>();
  net::io_context io;
  websocket::stream<tcp::socket> ws(Connect(port(), io));
  ws.handshake("127.0.0.1", "/api/ws");
  constexpr int kUpdates = 30;
  for (int i = 1; i <= kUpdates; ++i) {
    const json request = {{"store", "vol"}, {"timestep", i % 2}, {"seq", i}, {"iso", 120}, {"phi", 40 + i},
                          {"theta", 3 * i}, {"width", 384}, {"height", 384}, {"format", "png"}};
    ws.write(net::buffer(request.dump()));
  }
  int64_t last = 0, received = 0;
  std::string image;
  while (last != kUpdates) {
    beast::flat_buffer buffer;
    ws.read(buffer);
    ASSERT_FALSE(ws.got_text()) << beast::buffers_to_string(buffer.data());
    const std::string message = beast::buffers_to_string(buffer.data());
    ASSERT_GE(message.size(), 4u);
    const uint32_t n = static_cast<uint8_t>(message[0]) | static_cast<uint8_t>(message[1]) << 8 |
                       static_cast<uint8_t>(message[2]) << 16 | static_cast<uint32_t>(static_cast<uint8_t>(message[3])) << 24;
    const json header = json::parse(message.substr(4, n));
    EXPECT_GT(header["seq"].get<int64_t>(), last);  // never an older frame after a newer one
    last = header["seq"].get<int64_t>();
    image = message.substr(4 + n);
    ++received;
  }
  EXPECT_LT(received, kUpdates);
  const json stats = json::parse(Get(port(), "/api/stats").body);
  EXPECT_GT(stats["superseded"].get<uint64_t>(), before);
  // The newest frame is the one its request asks for.
  Voxstore({"render", "--store", "vol", "--timestep", "0", "--iso", "120", "--view", "far", "--phi", "70", "--theta",
            "90", "--size", "384x384", "--out", "ws.png"});
  EXPECT_TRUE(image == ReadFile("ws.png"));
  ws.close(websocket::close_code::normal);
}

TEST_F(ServeTest, BadRequestsGetOneLineErrors) {
  const std::string render = "/api/stores/vol/steps/0/render";
  ExpectError(Post(port(), render, "{not json"), 400);
  ExpectError(Post(port(), render, R"({"iso": 120, "width": 5000})"), 400);
  ExpectError(Post(port(), render, R"({"iso": 300})"), 400);
  ExpectError(Post(port(), render, R"({"iso": "high"})"), 400);
  ExpectError(Post(port(), render, R"({})"), 400);
  ExpectError(Post(port(), render, R"({"iso": 120, "k": -1})"), 400);
  ExpectError(Post(port(), render, R"({"mode": "dvr", "tf": "no-such-preset"})"), 400);
  ExpectError(Post(port(), render, R"({"iso": 120, "camera": {"eye": [1, 1, 1]}})"), 400);
  ExpectError(Post(port(), render, R"({"iso": 120, "format": "gif"})"), 400);
  ExpectError(Get(port(), render), 405);
  ExpectError(Get(port(), "/api/stores/nope/steps/0"), 404);
  ExpectError(Get(port(), "/api/stores/vol/steps/7"), 404);
  ExpectError(Get(port(), "/api/stores/vol/steps/7/histogram"), 404);
  ExpectError(Post(port(), "/api/stores/vol/steps/7/render", R"({"iso": 120})"), 404);
  ExpectError(Get(port(), "/api/stores/vol/steps/x"), 400);
  ExpectError(Get(port(), "/api/stores/vol/steps/0\xfb"), 400);  // quoted back, but not as bad UTF-8
  ExpectError(Get(port(), "/api/stores/n\xc3\x28/steps/0"), 404);
  ExpectError(Get(port(), "/api/stores/vol/steps/0/query"), 400);
  ExpectError(Get(port(), "/api/stores/vol/steps/0/query?iso=nan"), 400);
  ExpectError(Get(port(), "/api/stores/vol/steps/0/query?iso=1e9"), 400);
  ExpectError(Get(port(), "/api/nothing"), 404);
  ExpectError(Request(port(), http::verb::delete_, "/api/stores"), 405);
  ExpectServing();
}

TEST_F(ServeTest, TraversalIsRefused) {
  for (const char* target : {"/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/api/stores/%2E%2E/steps/0",
                             "/a/./b", "/%2fetc%2fpasswd", "/..%5c..%5cetc", "/a%00b", "/%zz"}) {
    ExpectError(Get(port(), target), 400);
  }
  for (const char* target : {"/etc/passwd", "/index.html/../app.js.map", "/page/app.js", "/tools/serve/page/app.js"}) {
    const Reply r = Get(port(), target);
    EXPECT_GE(r.status, 400u) << target;
    EXPECT_LT(r.status, 500u) << target;
  }
  ExpectServing();
}

TEST_F(ServeTest, OversizedHeadersAndBodiesAreRefused) {
  ExpectError(Get(port(), "/api/stores", {{"X-Padding", std::string(20000, 'a')}}), 431);
  ExpectError(Post(port(), "/api/stores/vol/steps/0/render", std::string(100000, ' ')), 413);
  ExpectServing();
}

TEST_F(ServeTest, SilentClientIsDroppedWhileOthersAreServed) {
  net::io_context io;
  tcp::socket silent = Connect(port(), io);
  tcp::socket partial = Connect(port(), io);
  net::write(partial, net::buffer(std::string("GET /api/stores HTTP/1.1\r\nHost: x\r\n")));  // never ends
  const auto start = std::chrono::steady_clock::now();
  ExpectServing();
  for (tcp::socket* s : {&silent, &partial}) {
    char byte;
    beast::error_code ec;
    s->read_some(net::buffer(&byte, 1), ec);  // blocks until the server drops the connection
    EXPECT_TRUE(ec) << "the server answered a request never sent";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 3.0);  // the idle timeout is 1 s
  ExpectServing();
}

TEST_F(ServeTest, ConnectionsPastTheBoundAreClosed) {
  tools::serve::ServeOptions o;
  o.stores = {"vol"};
  o.fs = fs_;
  o.port = 0;
  o.max_connections = 3;
  o.idle_timeout = std::chrono::milliseconds(1000);
  auto server = tools::serve::Server::Start(o);
  ASSERT_TRUE(server.ok());
  const uint16_t p = (*server)->port();
  net::io_context io;
  std::vector<tcp::socket> idle;
  for (int i = 0; i < 3; ++i) idle.push_back(Connect(p, io));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // accepted
  EXPECT_EQ(Get(p, "/api/stores").status, 0u);  // closed unanswered
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the idle ones time out
  const Reply r = Get(p, "/api/stats");
  ASSERT_EQ(r.status, 200u);
  EXPECT_GE(json::parse(r.body)["refused_connections"].get<uint64_t>(), 1u);
}

TEST_F(ServeTest, TokenIsRequiredOnEveryRequest) {
  auto server = StartServer("s3cret-token");
  ASSERT_NE(server, nullptr);
  const uint16_t p = server->port();
  ExpectError(Get(p, "/api/stores"), 401);
  ExpectError(Get(p, "/"), 401);
  ExpectError(Get(p, "/api/stores?token=wrong"), 401);
  ExpectError(Get(p, "/api/stores", {{"Authorization", "Bearer s3cret-tokeX"}}), 401);
  ExpectError(Get(p, "/api/stores", {{"Authorization", "Bearer s3cret"}}), 401);
  EXPECT_EQ(Get(p, "/api/stores?token=s3cret-token").status, 200u);
  EXPECT_EQ(Get(p, "/api/stores", {{"Authorization", "Bearer s3cret-token"}}).status, 200u);
  const Reply page = Get(p, "/?token=s3cret-token");
  ASSERT_EQ(page.status, 200u);
  const std::string cookie = page.header("Set-Cookie").substr(0, page.header("Set-Cookie").find(';'));
  EXPECT_EQ(cookie, "voxstore_token=s3cret-token");
  EXPECT_EQ(Get(p, "/app.js", {{"Cookie", cookie}}).status, 200u);
  // A WebSocket upgrade needs it too.
  net::io_context io;
  beast::websocket::stream<tcp::socket> ws(Connect(p, io));
  beast::error_code ec;
  ws.handshake("127.0.0.1", "/api/ws", ec);
  EXPECT_TRUE(ec);
}

TEST_F(ServeTest, NonLoopbackHostNeedsAToken) {
  tools::serve::ServeOptions o;
  o.stores = {"vol"};
  o.fs = fs_;
  o.host = "0.0.0.0";
  o.port = 0;
  auto server = tools::serve::Server::Start(o);
  ASSERT_FALSE(server.ok());
  EXPECT_NE(server.status().message().find("token"), std::string::npos);
  EXPECT_TRUE(tools::serve::IsLoopbackHost("127.0.0.1"));
  EXPECT_TRUE(tools::serve::IsLoopbackHost("::1"));
  EXPECT_TRUE(tools::serve::IsLoopbackHost("localhost"));
  EXPECT_FALSE(tools::serve::IsLoopbackHost("0.0.0.0"));
  EXPECT_FALSE(tools::serve::IsLoopbackHost("192.168.1.2"));
}

TEST_F(ServeTest, UnknownStoreFailsAtStart) {
  tools::serve::ServeOptions o;
  o.stores = {"missing"};
  o.fs = fs_;
  o.port = 0;
  auto server = tools::serve::Server::Start(o);
  ASSERT_FALSE(server.ok());
  EXPECT_NE(server.status().message().find("missing"), std::string::npos);
}

}  // namespace
}  // namespace voxstore
