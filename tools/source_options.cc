#include "tools/source_options.h"

#include <algorithm>

namespace voxstore::tools {

namespace po = boost::program_options;

void AddSourceOptions(po::options_description* options, SourceArgs* args) {
  options->add_options()
      ("input", po::value(&args->input),
       "input volume: .raw[.zst|.gz], .nrrd, .nhdr, .mhd, .mha, .nii[.gz], .hdr (+ .img), .h5 (with --dataset), "
       ".tif/.tiff/.btf stacks (one page per slice), a directory of slices (with --slices) or of a DICOM series, a DICOMDIR; "
       "with ingest --timesteps, a printf pattern naming one of these per step (run/step_%04d.nhdr)")
      ("slices", po::value(&args->slices),
       "printf-style pattern of the slice files in --input, e.g. CThead.%d (raw) or img_%04d.tif (TIFF)")
      ("dims", po::value(&args->dims), "raw input grid X,Y,Z (default: from a name like vol_64x64x64_uint8.raw)")
      ("type", po::value(&args->type), "raw sample type: uint8, uint16, int16, float32")
      ("endian", po::value(&args->endian)->default_value("little"), "raw byte order: little or big")
      ("header-bytes", po::value(&args->header_bytes)->default_value(0), "raw bytes to skip at the start of each file")
      ("volume", po::value(&args->volume)->default_value(0), "4-D input (NIfTI, HDF5): the volume (time step) to read, from 0 (ingest --timesteps reads several)")
      ("dataset", po::value(&args->dataset), "HDF5: the dataset to read, e.g. /scan/density (the error lists them)")
      ("time-axis", po::value(&args->time_axis)->default_value(0), "4-D HDF5 dataset: its time axis (0-3, C order); the others are z, y, x")
      ("series", po::value(&args->series), "DICOM directory with several series: the SeriesInstanceUID to read");
}

Result<SourceSpec> MakeSourceSpec(const SourceArgs& args) {
  if (args.input.empty()) return Status::InvalidArgument("--input: required (the volume to read)");
  SourceSpec spec;
  spec.path = args.input;
  spec.slice_pattern = args.slices;
  spec.raw.header_bytes = args.header_bytes;
  spec.volume = args.volume;
  spec.dataset = args.dataset;
  spec.time_axis = args.time_axis;
  spec.series = args.series;
  if (args.volume < 0) return Status::InvalidArgument("--volume " + std::to_string(args.volume) + ": expected 0 or more");
  if (args.endian == "little") {
    spec.raw.endian = Endian::kLittle;
  } else if (args.endian == "big") {
    spec.raw.endian = Endian::kBig;
  } else {
    return Status::InvalidArgument("--endian '" + args.endian + "': expected little or big");
  }
  if (!args.type.empty()) {
    spec.raw.type = ParseScalarType(args.type);
    if (!spec.raw.type) {
      return Status::InvalidArgument("--type '" + args.type + "': expected uint8, uint16, int16 or float32");
    }
  }
  if (!args.dims.empty()) {
    std::string dims = args.dims;
    // A slice stack needs only the slice size; its depth comes from the files.
    if (!args.slices.empty() && std::count(dims.begin(), dims.end(), ',') == 1) dims += ",2";
    VOXSTORE_ASSIGN_OR_RETURN(spec.raw.dims, ParseDims(dims));
  }
  return spec;
}

}  // namespace voxstore::tools
