// voxstore synth: generate a synthetic volume (storage/procedural) as raw files, each with a
// detached NRRD header beside it. Every file is written to PATH.tmp and renamed into place, so a
// killed run never leaves a partial file under a final name.
#include <algorithm>
#include <ostream>
#include <vector>

#include "storage/procedural/procedural_source.h"
#include "tools/cli_values.h"
#include "tools/command.h"
#include "tools/raw_volume_output.h"
#include "tools/terminal_progress.h"

namespace voxstore::tools {
namespace {

namespace po = boost::program_options;

constexpr char kRawSuffix[] = ".raw";
constexpr char kHelp[] =
    "Writes a synthetic volume as PATH.raw (samples x fastest, then y, then z; little endian) and a\n"
    "detached NRRD header PATH.nhdr beside it. With --timesteps A:B (inclusive) one pair per step is\n"
    "written, with _tNNNN inserted before .raw: out.raw -> out_t0003.raw + out_t0003.nhdr.\n"
    "Kinds (storage/procedural/README.md): rmi (Richtmyer-Meshkov-like mixing, evolves over\n"
    "--total-timesteps), sphere (linear distance field), marschner-lobb, noise (white noise).\n\n"
    "synth options";

// out.raw → out_t0003.raw when writing a series.
std::string StepPath(const std::string& raw_path, int64_t timestep, bool series) {
  if (!series) return raw_path;
  std::string digits = std::to_string(timestep);
  if (digits.size() < 4) digits.insert(0, 4 - digits.size(), '0');
  return raw_path.substr(0, raw_path.size() - 4) + "_t" + digits + kRawSuffix;
}

}  // namespace

int RunSynth(const std::vector<std::string>& args, CommandContext& ctx) {
  po::options_description options(kHelp);
  std::string kind, dims_text, type_text, out, timesteps_text;
  ProceduralSpec spec;
  // clang-format off
  options.add_options()
      ("kind", po::value(&kind)->required(), "rmi, sphere, marschner-lobb or noise")
      ("dims", po::value(&dims_text)->required(), "X,Y,Z (each at least 2)")
      ("type", po::value(&type_text)->default_value("uint8"), "uint8, uint16, int16 or float32")
      ("seed", po::value(&spec.seed)->default_value(1), "random seed (rmi, noise)")
      ("out", po::value(&out)->required(), "output PATH.raw (the header goes to PATH.nhdr)")
      ("timestep", po::value(&spec.timestep)->default_value(0), "the time step to write")
      ("timesteps", po::value(&timesteps_text), "A:B: write every step from A to B inclusive")
      ("total-timesteps", po::value(&spec.timesteps)->default_value(270), "length of the simulated run (rmi)")
      ("threads", po::value(&spec.threads)->default_value(0), "threads (0 = all cores)");
  // clang-format on
  po::variables_map vm;
  bool help = false;
  if (!ParseCommandLine("synth", options, args, ctx, &vm, &help)) return 2;
  if (help) return 0;

  spec.kind = kind;
  auto dims = ParseDims(dims_text);
  if (!dims.ok()) return ReportError("synth", dims.status(), ctx);
  spec.dims = *dims;
  const auto type = ParseScalarType(type_text);
  if (!type) {
    return ReportError(
        "synth",
        Status::InvalidArgument("--type '" + type_text + "': expected uint8, uint16, int16 or float32"), ctx);
  }
  spec.type = *type;
  if (out.size() <= 4 || !out.ends_with(kRawSuffix)) {
    return ReportError("synth",
                       Status::InvalidArgument("--out '" + out + "': expected a path ending in .raw"), ctx);
  }
  std::vector<int64_t> steps = {spec.timestep};
  const bool series = vm.count("timesteps") > 0;
  if (series) {
    if (!vm["timestep"].defaulted()) {
      return ReportError("synth", Status::InvalidArgument("give --timestep or --timesteps, not both"), ctx);
    }
    auto range = ParseIntRange("timesteps", timesteps_text);
    if (!range.ok()) return ReportError("synth", range.status(), ctx);
    if (range->back() >= spec.timesteps) {
      return ReportError("synth",
                         Status::InvalidArgument("--timesteps '" + timesteps_text +
                                                 "': steps must be below --total-timesteps " +
                                                 std::to_string(spec.timesteps)),
                         ctx);
    }
    steps = std::move(range).value();
  }

  for (int64_t t : steps) {
    spec.timestep = static_cast<int>(t);
    auto source = MakeProceduralSource(spec);
    if (!source.ok()) return ReportError("synth", source.status(), ctx);
    const std::string raw_path = StepPath(out, t, series);
    const std::string header_path = raw_path.substr(0, raw_path.size() - 4) + ".nhdr";
    {
      TerminalProgress progress(ctx.out, ctx.interactive, "synth " + BaseName(raw_path));
      const Status written = WriteRawVolume(ctx.fs, source->get(), raw_path, &progress);
      if (!written.ok()) return ReportError("synth", written, ctx);
    }
    const Status header = WriteFileAtomically(ctx.fs, header_path, NrrdHeader(**source, BaseName(raw_path)));
    if (!header.ok()) return ReportError("synth", header, ctx);
    const VolumeInfo& info = (*source)->info();
    ctx.out << "wrote " << raw_path << " (" << DimsToString(info.dims) << " " << ScalarTypeName(info.type)
            << ", " << info.TotalBytes() << " bytes) + " << header_path << "\n";
  }
  return 0;
}

}  // namespace voxstore::tools
