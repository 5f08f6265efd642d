#include "storage/sources/dicom_series_source.h"

#include <gdcmDirectory.h>
#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmScanner.h>
#include <gdcmSystem.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <vector>

#include "storage/sources/rescaled_source.h"
#include "storage/sources/stream_volume_source.h"

namespace voxstore {
namespace {

const gdcm::Tag kSeriesUid(0x0020, 0x000e), kPosition(0x0020, 0x0032), kOrientation(0x0020, 0x0037),
    kPixelSpacing(0x0028, 0x0030), kRows(0x0028, 0x0010), kColumns(0x0028, 0x0011), kSamples(0x0028, 0x0002),
    kBitsAllocated(0x0028, 0x0100), kBitsStored(0x0028, 0x0101), kPixelRepresentation(0x0028, 0x0103),
    kSlope(0x0028, 0x1053), kIntercept(0x0028, 0x1052);

// "0.5\0.5" → {0.5, 0.5}; empty when the text is missing or not numbers.
std::vector<double> Numbers(const char* text) {
  std::vector<double> out;
  if (text == nullptr) return out;
  std::string s(text);
  std::replace(s.begin(), s.end(), '\\', ' ');
  std::istringstream in(s);
  for (double v; in >> v;) out.push_back(v);
  if (!in.eof()) return {};
  return out;
}

std::string Trimmed(const char* text) {
  std::string s = text ? text : "";
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

// The text of `tag` in `ds`, trailing padding removed; empty when absent.
std::string TextOf(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
  if (!ds.FindDataElement(tag)) return "";
  const gdcm::ByteValue* value = ds.GetDataElement(tag).GetByteValue();
  if (value == nullptr) return "";
  return Trimmed(std::string(value->GetPointer(), value->GetLength()).c_str());
}

// The image files a DICOMDIR lists: the ReferencedFileID of its IMAGE directory records, relative
// to the DICOMDIR's folder (components separated by '\').
Result<std::vector<std::string>> DicomDirImages(const std::string& dicomdir) {
  const gdcm::Tag kRecords(0x0004, 0x1220), kRecordType(0x0004, 0x1430), kFileId(0x0004, 0x1500);
  gdcm::Reader reader;
  reader.SetFileName(dicomdir.c_str());
  if (!reader.Read()) return Status::Corruption(dicomdir + ": not a DICOM file (expected a DICOMDIR)");
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  if (!ds.FindDataElement(kRecords))
    return Status::Corruption(dicomdir + ": a DICOMDIR without a directory record sequence (0004,1220)");
  const gdcm::SmartPointer<gdcm::SequenceOfItems> records = ds.GetDataElement(kRecords).GetValueAsSQ();
  const std::string folder = dicomdir.substr(0, dicomdir.find_last_of('/') + 1);
  std::vector<std::string> files;
  for (size_t i = 1; records && i <= records->GetNumberOfItems(); ++i) {
    const gdcm::DataSet& record = records->GetItem(i).GetNestedDataSet();
    if (TextOf(record, kRecordType) != "IMAGE") continue;
    std::string id = TextOf(record, kFileId);
    if (id.empty() || id.find("..") != std::string::npos) {
      return Status::Corruption(dicomdir + ": IMAGE record " + std::to_string(i) +
                                ": expected a ReferencedFileID inside its folder, got '" + id + "'");
    }
    std::replace(id.begin(), id.end(), '\\', '/');
    files.push_back(folder + id);
  }
  if (files.empty()) return Status::InvalidArgument(dicomdir + ": the DICOMDIR lists no IMAGE records");
  return files;
}

// The files a series is looked for in: the images a DICOMDIR lists (named, or in the folder
// named), else a folder's own files.
Result<std::vector<std::string>> CandidateFiles(const std::string& input) {
  const bool named = input == "DICOMDIR" || (input.size() > 9 && input.compare(input.size() - 9, 9, "/DICOMDIR") == 0);
  if (named) return DicomDirImages(input);
  const std::string dicomdir = input + "/DICOMDIR";
  if (gdcm::System::FileExists(dicomdir.c_str())) return DicomDirImages(dicomdir);
  gdcm::Directory listing;
  // Load() counts the files; GetFilenames() may only be asked after a Load() that found some.
  if (listing.Load(input, /*recursive=*/false) == 0) return std::vector<std::string>{};
  return listing.GetFilenames();
}

// Collects GDCM's warnings and errors (which it prints to stderr) while alive; GDCM reports some
// damage, such as truncated pixel data, only there.
class GdcmMessages {
 public:
  GdcmMessages() : warning_(gdcm::Trace::GetWarningStream()), error_(gdcm::Trace::GetErrorStream()) {
    gdcm::Trace::SetWarningStream(text_);
    gdcm::Trace::SetErrorStream(text_);
  }
  ~GdcmMessages() {
    gdcm::Trace::SetWarningStream(warning_);
    gdcm::Trace::SetErrorStream(error_);
  }
  // "Incomplete Pixel Data found" and the like, or empty.
  std::string Damage() const {
    const std::string text = text_.str();
    const size_t at = text.find("Incomplete");
    if (at == std::string::npos) return "";
    const size_t end = text.find('\n', at);
    return text.substr(at, end == std::string::npos ? std::string::npos : end - at);
  }

 private:
  std::ostream& warning_;
  std::ostream& error_;
  std::ostringstream text_;
};

struct Slice {
  std::string file;
  double position = 0;  // along the slice normal
  std::array<double, 3> patient_position{};  // ImagePositionPatient: the centre of its first pixel
};

// Patient coordinates (LPS) of voxel (i, j, k): the first slice's ImagePositionPatient plus i
// columns along the row direction, j rows along the column direction (ImageOrientationPatient,
// PixelSpacing) and k slices along the step from the first sorted slice to the last.
WorldFrame PatientFrame(const std::vector<double>& orientation, const std::array<double, 3>& spacing,
                        const std::vector<Slice>& slices) {
  const std::array<double, 3>& first = slices.front().patient_position;
  const std::array<double, 3>& last = slices.back().patient_position;
  const double steps = static_cast<double>(slices.size() - 1);
  WorldFrame frame{.space = "LPS"};
  for (size_t row = 0; row < 3; ++row) {
    double* m = &frame.voxel_to_world[row * 4];
    m[0] = orientation[row] * spacing[0];
    m[1] = orientation[3 + row] * spacing[1];
    m[2] = (last[row] - first[row]) / steps;
    m[3] = first[row];
  }
  return frame;
}

class DicomSeriesSource final : public VolumeSource {
 public:
  DicomSeriesSource(std::vector<Slice> slices, const VolumeInfo& info, std::string description)
      : slices_(std::move(slices)), info_(info), description_(std::move(description)) {}

  const VolumeInfo& info() const override { return info_; }

  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    VOXSTORE_RETURN_IF_ERROR(CheckSliceRange(info_, z_begin, z_count));
    for (int64_t z = z_begin; z < z_begin + z_count; ++z) {
      const std::string& file = slices_[static_cast<size_t>(z)].file;
      GdcmMessages messages;
      gdcm::ImageReader reader;
      reader.SetFileName(file.c_str());
      if (!reader.Read()) return Status::Corruption(file + ": cannot read the DICOM image (GDCM)");
      const gdcm::Image& image = reader.GetImage();
      const uint64_t bytes = static_cast<uint64_t>(info_.SliceBytes());
      if (image.GetDimension(0) != info_.dims.x || image.GetDimension(1) != info_.dims.y ||
          image.GetBufferLength() != bytes) {
        return Status::Corruption(file + ": pixel data of " + std::to_string(image.GetBufferLength()) +
                                  " bytes, expected " + std::to_string(bytes) + " (" +
                                  std::to_string(info_.dims.x) + "x" + std::to_string(info_.dims.y) + " " +
                                  std::string(ScalarTypeName(info_.type)) + ")");
      }
      if (!image.GetBuffer(static_cast<char*>(out) + (z - z_begin) * info_.SliceBytes())) {
        return Status::Corruption(file + ": cannot decode the pixel data (GDCM)");
      }
      if (const std::string damage = messages.Damage(); !damage.empty()) {
        return Status::Corruption(file + ": truncated pixel data (GDCM: " + damage + ")");
      }
    }
    return Status::Ok();
  }

  std::string Describe() const override { return description_; }

 private:
  std::vector<Slice> slices_;
  VolumeInfo info_;
  std::string description_;
};

std::string SeriesList(const std::map<std::string, std::vector<std::string>>& series) {
  std::string out;
  for (const auto& [uid, files] : series) {
    if (!out.empty()) out += ", ";
    out += (uid.empty() ? std::string("(no SeriesInstanceUID)") : uid);
    out += " (" + std::to_string(files.size()) + " files)";
  }
  return out;
}

}  // namespace

Result<std::unique_ptr<VolumeSource>> OpenDicomSeriesSource(const std::string& directory,
                                                            const std::string& series) {
  GdcmMessages messages;  // GDCM's complaints (non-DICOM files, a DICOMDIR that is not one) are not ours to print
  VOXSTORE_ASSIGN_OR_RETURN(const std::vector<std::string> candidates, CandidateFiles(directory));
  gdcm::Scanner scanner;
  for (const gdcm::Tag& tag : {kSeriesUid, kPosition, kOrientation, kPixelSpacing, kRows, kColumns, kSamples,
                               kBitsAllocated, kBitsStored, kPixelRepresentation, kSlope, kIntercept}) {
    scanner.AddTag(tag);
  }
  if (candidates.empty() || !scanner.Scan(candidates)) {
    return Status::InvalidArgument(
        directory +
        ": is a directory with no DICOM files; a slice stack needs a slice pattern (e.g. CThead.%d)");
  }
  std::map<std::string, std::vector<std::string>> by_series;
  for (const std::string& file : candidates) {
    if (scanner.IsKey(file.c_str()))
      by_series[Trimmed(scanner.GetValue(file.c_str(), kSeriesUid))].push_back(file);
  }
  if (by_series.empty()) {
    return Status::InvalidArgument(
        directory +
        ": is a directory with no DICOM files; a slice stack needs a slice pattern (e.g. CThead.%d)");
  }
  const std::vector<std::string>* files = nullptr;
  if (series.empty()) {
    if (by_series.size() > 1) {
      return Status::InvalidArgument(directory + ": " + std::to_string(by_series.size()) +
                                     " series; pick one with --series UID: " + SeriesList(by_series));
    }
    files = &by_series.begin()->second;
  } else {
    auto it = by_series.find(series);
    if (it == by_series.end()) {
      return Status::NotFound(directory + ": no series " + series + "; the directory holds " +
                              SeriesList(by_series));
    }
    files = &it->second;
  }
  auto value = [&](const std::string& file, const gdcm::Tag& tag) {
    return scanner.GetValue(file.c_str(), tag);
  };
  const std::string& first = files->front();
  const std::vector<double> orientation = Numbers(value(first, kOrientation));
  const std::vector<double> pixel_spacing = Numbers(value(first, kPixelSpacing));
  if (orientation.size() != 6)
    return Status::Corruption(first + ": ImageOrientationPatient: expected 6 numbers");
  const std::array<double, 3> normal = {orientation[1] * orientation[5] - orientation[2] * orientation[4],
                                        orientation[2] * orientation[3] - orientation[0] * orientation[5],
                                        orientation[0] * orientation[4] - orientation[1] * orientation[3]};
  const std::string rows = Trimmed(value(first, kRows)), columns = Trimmed(value(first, kColumns));
  const std::string bits = Trimmed(value(first, kBitsAllocated)),
                    signedness = Trimmed(value(first, kPixelRepresentation));
  const std::string samples = Trimmed(value(first, kSamples)), slope_text = Trimmed(value(first, kSlope));
  const std::string intercept_text = Trimmed(value(first, kIntercept));
  VolumeInfo info;
  if (samples != "1" && !samples.empty()) {
    return Status::Unsupported(first + ": " + samples +
                               " samples per pixel are not supported (one grey channel)");
  }
  if (bits == "8" && signedness != "1") {
    info.type = ScalarType::kUint8;
  } else if (bits == "16") {
    info.type = signedness == "1" ? ScalarType::kInt16 : ScalarType::kUint16;
  } else {
    return Status::Unsupported(first + ": BitsAllocated " + bits + " (PixelRepresentation " + signedness +
                               ") is not supported (8 unsigned or 16)");
  }
  info.dims.x = std::atoll(columns.c_str());
  info.dims.y = std::atoll(rows.c_str());
  info.dims.z = static_cast<int64_t>(files->size());
  if (pixel_spacing.size() == 2 && pixel_spacing[0] > 0 && pixel_spacing[1] > 0) {
    info.spacing[0] = pixel_spacing[1];
    info.spacing[1] = pixel_spacing[0];
  }

  std::vector<Slice> slices;
  for (const std::string& file : *files) {
    if (Trimmed(value(file, kRows)) != rows || Trimmed(value(file, kColumns)) != columns ||
        Trimmed(value(file, kBitsAllocated)) != bits ||
        Trimmed(value(file, kPixelRepresentation)) != signedness) {
      return Status::Corruption(file + ": " + Trimmed(value(file, kColumns)) + "x" +
                                Trimmed(value(file, kRows)) + " pixels of " +
                                Trimmed(value(file, kBitsAllocated)) + " bits, expected " + columns + "x" +
                                rows + " of " + bits + " like " + first);
    }
    if (Trimmed(value(file, kSlope)) != slope_text || Trimmed(value(file, kIntercept)) != intercept_text) {
      return Status::Unsupported(file + ": Rescale Slope/Intercept differ from " + first +
                                 "'s (one rescale per series is supported)");
    }
    const std::vector<double> position = Numbers(value(file, kPosition));
    if (position.size() != 3) return Status::Corruption(file + ": ImagePositionPatient: expected 3 numbers");
    slices.push_back({file, position[0] * normal[0] + position[1] * normal[1] + position[2] * normal[2],
                      {position[0], position[1], position[2]}});
  }
  std::sort(slices.begin(), slices.end(),
            [](const Slice& a, const Slice& b) { return a.position < b.position; });
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(info.dims, directory + ": columns x rows x slices"));
  const double mean_gap =
      (slices.back().position - slices.front().position) / static_cast<double>(slices.size() - 1);
  for (size_t i = 1; i < slices.size(); ++i) {
    const double gap = slices[i].position - slices[i - 1].position;
    if (!(mean_gap > 0) || std::fabs(gap - mean_gap) > 0.01 * mean_gap) {
      return Status::Corruption(directory + ": slices " + slices[i - 1].file + " and " + slices[i].file +
                                " are " + std::to_string(gap) + " apart along the slice normal, expected " +
                                std::to_string(mean_gap) + " (evenly spaced, distinct positions)");
    }
  }
  info.spacing[2] = mean_gap;
  info.world = PatientFrame(orientation, info.spacing, slices);
  const std::string uid = by_series.size() > 1 || !series.empty() ? " series " + series : "";
  std::string description = "dicom " + directory + uid + " (" + std::to_string(slices.size()) + " slices)";
  auto source = std::make_unique<DicomSeriesSource>(std::move(slices), info, description);
  const std::vector<double> slope = Numbers(slope_text.c_str()), intercept = Numbers(intercept_text.c_str());
  const double s = slope.size() == 1 ? slope[0] : 1.0, b = intercept.size() == 1 ? intercept[0] : 0.0;
  if (!IsRescaling(s, b)) return std::unique_ptr<VolumeSource>(std::move(source));
  return NewRescaledSource(std::move(source), s, b, description + " rescaled",
                           std::atoi(Trimmed(value(first, kBitsStored)).c_str()));
}

}  // namespace voxstore
