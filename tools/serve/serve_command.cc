// voxstore serve: explore stores in a web browser (tools/serve/README.md). Opens the stores, prints
// the URL to open (with the token when one is needed) and serves until SIGINT or SIGTERM.
#include <pthread.h>

#include <csignal>
#include <ostream>

#include "tools/cli_values.h"
#include "tools/command.h"
#include "tools/serve/server.h"
#include "tools/serve/token.h"

namespace voxstore::tools {

namespace po = boost::program_options;

int RunServe(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options("serve options");
  serve::ServeOptions o;
  std::string renderer_budget, memory_budget;
  int port = 8080;
  options.add_options()
      ("store", po::value(&o.stores)->required(), "store directory to serve (repeat for several)")
      ("port", po::value(&port)->default_value(8080), "TCP port (0: any free one)")
      ("host", po::value(&o.host)->default_value("127.0.0.1"), "address to listen on; any but loopback needs a token")
      ("token", po::value(&o.token), "access token (default: none on loopback, a random one otherwise)")
      ("cache-budget", po::value(&renderer_budget)->default_value("256M"), "block cache of each warm renderer (one per store and time step)")
      ("memory-budget", po::value(&memory_budget)->default_value("1G"), "all warm renderers' caches together: the least recently used go beyond it")
      ("max-size", po::value(&o.max_image_side)->default_value(4096), "largest image side a request may ask for")
      ("render-workers", po::value(&o.render_workers)->default_value(1), "frames rendered at once (each uses every core)")
      ("max-connections", po::value(&o.max_connections)->default_value(256), "open connections; past it new ones are closed at once");
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("serve", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;
  auto fail = [&](const Status& s) { return ReportError("serve", s, ctx); };
  if (port < 0 || port > 65535) return fail(Status::InvalidArgument("--port " + std::to_string(port) + ": expected 0..65535"));
  o.port = static_cast<uint16_t>(port);
  if (o.max_image_side < 1 || o.max_image_side > 16384) return fail(Status::InvalidArgument("--max-size: expected 1..16384"));
  if (o.render_workers < 1 || o.render_workers > 64) return fail(Status::InvalidArgument("--render-workers: expected 1..64"));
  if (o.max_connections < 1) return fail(Status::InvalidArgument("--max-connections: expected >= 1"));
  auto per = ParseByteSize("--cache-budget", renderer_budget);
  if (!per.ok()) return fail(per.status());
  auto all = ParseByteSize("--memory-budget", memory_budget);
  if (!all.ok()) return fail(all.status());
  o.renderer_budget = *per;
  o.memory_budget = *all;
  if (!serve::IsLoopbackHost(o.host) && o.token.empty()) o.token = serve::RandomToken();
  o.fs = ctx.fs;

  // SIGINT and SIGTERM are taken by sigwait below, so every thread the server starts blocks them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  auto server = serve::Server::Start(o);
  if (!server.ok()) return fail(server.status());
  std::string url = "http://" + (o.host.find(':') != std::string::npos ? "[" + o.host + "]" : o.host) + ":" +
                    std::to_string((*server)->port()) + "/";
  if (!o.token.empty()) url += "?token=" + o.token;
  ctx.out << "voxstore serve: " << o.stores.size() << " store(s); open " << url << "\n"
          << "  (Ctrl-C stops the server)" << std::endl;
  int signal = 0;
  sigwait(&stop_signals, &signal);
  (*server)->Stop();
  ctx.out << "voxstore serve: stopped" << std::endl;
  return 0;
}

}  // namespace voxstore::tools
