// The command-line options that name an input volume (ingest, and any command that reads one),
// turned into a SourceSpec (voxstore/volume_source.h).
#pragma once

#include <string>

#include <boost/program_options.hpp>

#include "voxstore/status.h"
#include "voxstore/volume_source.h"

namespace voxstore::tools {

struct SourceArgs {
  std::string input, slices, dims, type, endian = "little", dataset, series;
  uint64_t header_bytes = 0;
  int64_t volume = 0;
  int time_axis = 0;
};

// Adds --input, --slices, --dims, --type, --endian, --header-bytes, --volume, --dataset,
// --time-axis and --series bound to *args.
void AddSourceOptions(boost::program_options::options_description* options, SourceArgs* args);

// Validates the parsed options into a spec: dims "X,Y,Z" (slice stacks: "X,Y" or "X,Y,Z"), a known
// type and endianness. One-line errors name the option.
Result<SourceSpec> MakeSourceSpec(const SourceArgs& args);

}  // namespace voxstore::tools
