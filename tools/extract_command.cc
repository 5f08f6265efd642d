// voxstore extract: read any box of a time step back from a store (Step::ReadBox, voxstore/store.h) as a
// raw file, with a detached NRRD header when the output is .nhdr.
#include <ostream>

#include "tools/command.h"
#include "tools/format.h"
#include "tools/raw_volume_output.h"
#include "tools/terminal_progress.h"
#include "voxstore/store.h"

namespace voxstore::tools {

namespace po = boost::program_options;

namespace {

constexpr char kHelp[] =
    "Reads the exact voxels of a box of a time step back from a store: from the bricks, and for\n"
    "constant metacells from their recorded value. The box is half-open: x1, y1, z1 are excluded\n"
    "(--box 0,0,10:512,512,11 is slice z = 10). --out X.nhdr writes X.raw and a detached NRRD header\n"
    "X.nhdr beside it; --out X.raw the samples alone (x fastest, then y, then z; little endian).\n\n"
    "extract options";

// The raw file's path for `out` (.nhdr or .raw); empty when `out` is neither.
std::string RawPathFor(const std::string& out) {
  if (out.size() > 5 && out.ends_with(".nhdr")) return out.substr(0, out.size() - 5) + ".raw";
  if (out.size() > 4 && out.ends_with(".raw")) return out;
  return "";
}

}  // namespace

int RunExtract(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options(kHelp);
  std::string store, box_text, out;
  int64_t timestep = 0;
  // clang-format off
  options.add_options()
      ("store", po::value(&store)->required(), "store directory")
      ("timestep", po::value(&timestep)->default_value(0), "time step to read")
      ("box", po::value(&box_text)->required(), "x0,y0,z0:x1,y1,z1 (voxels; x1, y1, z1 excluded)")
      ("out", po::value(&out)->required(), "output X.nhdr (+ X.raw) or X.raw");
  // clang-format on
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("extract", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;

  const std::string raw_path = RawPathFor(out);
  if (raw_path.empty()) {
    return ReportError("extract", Status::InvalidArgument("--out '" + out + "': expected a path ending in .nhdr or .raw"), ctx);
  }
  auto box = ParseVoxelBox(box_text);
  if (!box.ok()) return ReportError("extract", box.status(), ctx);
  auto opened = Store::Open(store, ctx.fs);
  if (!opened.ok()) return ReportError("extract", opened.status(), ctx);
  auto step = (*opened)->OpenStep(timestep);
  if (!step.ok()) return ReportError("extract", step.status(), ctx);
  auto source = (*step)->ReadBox(*box);
  if (!source.ok()) return ReportError("extract", source.status(), ctx);
  {
    TerminalProgress progress(ctx.out, ctx.interactive, "extract");
    const Status written = WriteRawVolume(ctx.fs, source->get(), raw_path, &progress);
    progress.Finish();
    if (!written.ok()) return ReportError("extract", written, ctx);
  }
  if (raw_path != out) {
    const Status header = WriteFileAtomically(ctx.fs, out, NrrdHeader(**source, BaseName(raw_path)));
    if (!header.ok()) return ReportError("extract", header, ctx);
  }
  const VolumeInfo& info = (*source)->info();
  ctx.out << "wrote " << raw_path << " (" << DimsToString(info.dims) << " " << ScalarTypeName(info.type) << ", "
          << info.TotalBytes() << " bytes)" << (raw_path != out ? " + " + out : "") << "\n";
  return 0;
}

}  // namespace voxstore::tools
