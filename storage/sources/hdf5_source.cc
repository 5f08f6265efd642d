#include "storage/sources/hdf5_source.h"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <optional>
#include <vector>

#include "storage/sources/stream_volume_source.h"

namespace voxstore {
namespace {

// Owns one HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    std::swap(id_, o.id_);
    std::swap(close_, o.close_);
    return *this;
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  bool ok() const { return id_ >= 0; }
  hid_t get() const { return id_; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

// The deepest message of the library's error stack (then cleared), e.g. "inflate() failed".
std::string LibraryError() {
  std::string message;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* err, void* data) -> herr_t {
        if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(data) = err->desc;
        return 0;
      },
      &message);
  H5Eclear2(H5E_DEFAULT);
  return message.empty() ? "unknown HDF5 error" : message;
}

// The sample type and the library's native memory type of a dataset type; nullopt when unsupported.
std::optional<std::pair<ScalarType, hid_t>> SampleType(hid_t type) {
  const H5T_class_t type_class = H5Tget_class(type);
  const size_t size = H5Tget_size(type);
  if (type_class == H5T_INTEGER) {
    const bool is_signed = H5Tget_sign(type) == H5T_SGN_2;
    if (size == 1 && !is_signed) return std::pair{ScalarType::kUint8, H5T_NATIVE_UINT8};
    if (size == 2 && is_signed) return std::pair{ScalarType::kInt16, H5T_NATIVE_INT16};
    if (size == 2 && !is_signed) return std::pair{ScalarType::kUint16, H5T_NATIVE_UINT16};
  } else if (type_class == H5T_FLOAT && size == 4) {
    return std::pair{ScalarType::kFloat32, H5T_NATIVE_FLOAT};
  }
  return std::nullopt;
}

std::string TypeText(hid_t type) {
  if (auto t = SampleType(type)) return std::string(ScalarTypeName(t->first));
  const H5T_class_t type_class = H5Tget_class(type);
  const std::string bits = std::to_string(H5Tget_size(type) * 8);
  if (type_class == H5T_INTEGER) return (H5Tget_sign(type) == H5T_SGN_2 ? "int" : "uint") + bits;
  if (type_class == H5T_FLOAT) return "float" + bits;
  return "class " + std::to_string(static_cast<int>(type_class));
}

// "/scan (64x64x32 uint16), /t (4x8x8x8 float32)": every dataset of the file, shapes in C order.
std::string ListDatasets(hid_t file) {
  std::vector<std::string> names;
  H5Lvisit(
      file, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t group, const char* name, const H5L_info_t*, void* data) -> herr_t {
        Handle object(H5Oopen(group, name, H5P_DEFAULT), H5Oclose);
        if (!object.ok() || H5Iget_type(object.get()) != H5I_DATASET) return 0;
        Handle space(H5Dget_space(object.get()), H5Sclose);
        Handle type(H5Dget_type(object.get()), H5Tclose);
        std::array<hsize_t, H5S_MAX_RANK> dims{};
        const int rank = H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
        std::string shape;
        for (int i = 0; i < rank; ++i) {
          if (i > 0) shape += 'x';
          shape += std::to_string(dims[static_cast<size_t>(i)]);
        }
        std::string entry = "/";
        entry.append(name).append(" (").append(shape).append(" ").append(TypeText(type.get())).append(")");
        static_cast<std::vector<std::string>*>(data)->push_back(std::move(entry));
        return 0;
      },
      &names);
  H5Eclear2(H5E_DEFAULT);
  if (names.empty()) return "no datasets";
  std::string out;
  for (const std::string& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

class Hdf5Source final : public VolumeSource {
 public:
  Hdf5Source(Handle file, Handle dataset, Handle file_space, hid_t memory_type, const VolumeInfo& info,
             int rank, int time_axis, int64_t volume, uint64_t chunk_cache_bytes, std::string description)
      : file_(std::move(file)),
        dataset_(std::move(dataset)),
        file_space_(std::move(file_space)),
        memory_type_(memory_type),
        info_(info),
        rank_(rank),
        time_axis_(time_axis),
        volume_(volume),
        chunk_cache_bytes_(chunk_cache_bytes),
        description_(std::move(description)) {}

  const VolumeInfo& info() const override { return info_; }
  uint64_t MemoryBytes() const override { return chunk_cache_bytes_; }

  Status ReadSlices(int64_t z_begin, int64_t z_count, void* out) override {
    VOXSTORE_RETURN_IF_ERROR(CheckSliceRange(info_, z_begin, z_count));
    if (z_count == 0) return Status::Ok();
    std::array<hsize_t, 4> start{}, count{};
    const std::array<int64_t, 3> zyx_start = {z_begin, 0, 0};
    const std::array<int64_t, 3> zyx_count = {z_count, info_.dims.y, info_.dims.x};
    for (int axis = 0, spatial = 0; axis < rank_; ++axis) {
      const size_t a = static_cast<size_t>(axis);
      if (rank_ == 4 && axis == time_axis_) {
        start[a] = static_cast<hsize_t>(volume_), count[a] = 1;
      } else {
        start[a] = static_cast<hsize_t>(zyx_start[static_cast<size_t>(spatial)]);
        count[a] = static_cast<hsize_t>(zyx_count[static_cast<size_t>(spatial)]);
        ++spatial;
      }
    }
    const std::array<hsize_t, 3> memory_dims = {static_cast<hsize_t>(z_count),
                                                static_cast<hsize_t>(info_.dims.y),
                                                static_cast<hsize_t>(info_.dims.x)};
    Handle memory_space(H5Screate_simple(3, memory_dims.data(), nullptr), H5Sclose);
    if (!memory_space.ok() ||
        H5Sselect_hyperslab(file_space_.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) <
            0 ||
        H5Dread(dataset_.get(), memory_type_, memory_space.get(), file_space_.get(), H5P_DEFAULT, out) < 0) {
      return Status::Corruption(description_ + ": reading slices [" + std::to_string(z_begin) + ", " +
                                std::to_string(z_begin + z_count) + ") failed: " + LibraryError());
    }
    return Status::Ok();
  }

  std::string Describe() const override { return description_; }

 private:
  Handle file_, dataset_, file_space_;
  hid_t memory_type_;
  VolumeInfo info_;
  int rank_, time_axis_;
  int64_t volume_;
  uint64_t chunk_cache_bytes_;
  std::string description_;
};

// Sizes the dataset's chunk cache to one layer of chunks along z, at most `cap` bytes, so that
// consecutive thin slabs decode each chunk once; *bytes: the size set (0 for a contiguous dataset).
Handle ChunkCacheAccess(hid_t dataset_creation, ScalarType type, const std::array<hsize_t, 4>& dims, int rank,
                        int time_axis, uint64_t cap, uint64_t* cache_bytes) {
  Handle access(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
  *cache_bytes = 0;
  if (H5Pget_layout(dataset_creation) != H5D_CHUNKED) return access;
  std::array<hsize_t, 4> chunk{};
  if (H5Pget_chunk(dataset_creation, rank, chunk.data()) != rank) return access;
  uint64_t chunk_bytes = ScalarSize(type), layer_chunks = 1;
  bool z_axis_seen = false;
  for (int axis = 0; axis < rank; ++axis) {
    const size_t a = static_cast<size_t>(axis);
    chunk_bytes *= chunk[a];
    if (rank == 4 && axis == time_axis) continue;
    if (!z_axis_seen) {  // the first spatial axis is z: one chunk deep
      z_axis_seen = true;
      continue;
    }
    layer_chunks *= (dims[a] + chunk[a] - 1) / chunk[a];
  }
  *cache_bytes = std::min(layer_chunks * chunk_bytes, cap);
  H5Pset_chunk_cache(access.get(), static_cast<size_t>(std::max<uint64_t>(layer_chunks * 8 + 1, 521)),
                     static_cast<size_t>(*cache_bytes), 1.0);
  return access;
}

}  // namespace

Result<std::unique_ptr<VolumeSource>> OpenHdf5Source(const std::string& path, const std::string& dataset_path,
                                                     int time_axis, int64_t volume, uint64_t cache_cap) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become our one-line messages, not stderr dumps
#if H5_VERSION_GE(1, 12, 0)
  const htri_t is_hdf5 = H5Fis_accessible(path.c_str(), H5P_DEFAULT);
#else
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
#endif
  if (is_hdf5 <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return Status::Corruption(path + ": expected an HDF5 file");
  }
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) return Status::Corruption(path + ": cannot open as HDF5: " + LibraryError());
  if (dataset_path.empty()) {
    return Status::InvalidArgument(path + ": --dataset is required; the file holds " +
                                   ListDatasets(file.get()));
  }
  const std::string name = path + " " + dataset_path;
  const htri_t exists = H5Lexists(file.get(), dataset_path.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  Handle probe(exists > 0 ? H5Oopen(file.get(), dataset_path.c_str(), H5P_DEFAULT) : H5I_INVALID_HID,
               H5Oclose);
  if (!probe.ok() || H5Iget_type(probe.get()) != H5I_DATASET) {
    H5Eclear2(H5E_DEFAULT);
    return Status::NotFound(name + ": no such dataset; the file holds " + ListDatasets(file.get()));
  }
  Handle dataset(H5Dopen2(file.get(), dataset_path.c_str(), H5P_DEFAULT), H5Dclose);
  Handle file_space(H5Dget_space(dataset.get()), H5Sclose);
  Handle type(H5Dget_type(dataset.get()), H5Tclose);
  if (!dataset.ok() || !file_space.ok() || !type.ok())
    return Status::Corruption(name + ": " + LibraryError());
  const int rank = H5Sget_simple_extent_ndims(file_space.get());
  if (rank != 3 && rank != 4) {
    return Status::Unsupported(name + ": rank " + std::to_string(rank) +
                               " is not supported (3: z, y, x; or 4 with --time-axis)");
  }
  std::array<hsize_t, 4> dims{};
  H5Sget_simple_extent_dims(file_space.get(), dims.data(), nullptr);
  const std::optional<std::pair<ScalarType, hid_t>> sample = SampleType(type.get());
  if (!sample) {
    return Status::Unsupported(name + ": type " + TypeText(type.get()) +
                               " is not supported (uint8, int16, uint16 or float32)");
  }
  if (rank == 4 && (time_axis < 0 || time_axis > 3)) {
    return Status::InvalidArgument(name + ": --time-axis " + std::to_string(time_axis) + ": expected 0 to 3");
  }
  const int64_t volumes = rank == 4 ? static_cast<int64_t>(dims[static_cast<size_t>(time_axis)]) : 1;
  if (volume < 0 || volume >= volumes) {
    return Status::InvalidArgument(
        name + ": volume " + std::to_string(volume) + " out of range; the dataset holds " +
        std::to_string(volumes) +
        (volumes == 1 ? " volume" : " volumes along axis " + std::to_string(time_axis)));
  }
  std::vector<int64_t> zyx;
  for (int axis = 0; axis < rank; ++axis) {
    if (!(rank == 4 && axis == time_axis))
      zyx.push_back(static_cast<int64_t>(dims[static_cast<size_t>(axis)]));
  }
  VolumeInfo info;
  info.type = sample->first;
  info.dims = Dims{zyx[2], zyx[1], zyx[0]};
  VOXSTORE_RETURN_IF_ERROR(ValidateDims(info.dims, name + ": shape"));

  Handle creation(H5Dget_create_plist(dataset.get()), H5Pclose);
  uint64_t cache_bytes = 0;
  Handle access = ChunkCacheAccess(creation.get(), info.type, dims, rank, time_axis,
                                   cache_cap > 0 ? std::min(cache_cap, kMaxChunkCacheBytes) : kMaxChunkCacheBytes,
                                   &cache_bytes);
  dataset = Handle(H5Dopen2(file.get(), dataset_path.c_str(), access.get()), H5Dclose);
  if (!dataset.ok()) return Status::Corruption(name + ": " + LibraryError());
  std::string description = "hdf5 " + name;
  if (volumes > 1) description += " volume " + std::to_string(volume) + " of " + std::to_string(volumes);
  return std::unique_ptr<VolumeSource>(new Hdf5Source(std::move(file), std::move(dataset),
                                                      std::move(file_space), sample->second, info, rank,
                                                      time_axis, volume, cache_bytes, std::move(description)));
}

}  // namespace voxstore
