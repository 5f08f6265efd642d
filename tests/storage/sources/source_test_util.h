// Helpers for the volume-source tests: synthetic volumes in every sample type and byte order,
// gzip/zlib/zstd encoders (independent of the decoders under test), file writing, a file system
// wrapper that counts bytes read, and a checker that reads a source in many slab orders.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "storage/base/endian.h"
#include "voxstore/scalar_type.h"
#include "voxstore/volume_info.h"
#include "voxstore/file_system.h"
#include "voxstore/volume_source.h"

namespace voxstore::testing {

inline constexpr ScalarType kAllTypes[] = {ScalarType::kUint8, ScalarType::kUint16, ScalarType::kInt16,
                                           ScalarType::kFloat32};

// Native-endian samples of a deterministic, non-smooth pattern that spans the type's range.
std::string MakeSamples(ScalarType type, const Dims& dims, uint64_t seed = 1);
// `native` samples re-encoded in `endian` byte order.
std::string EncodeSamples(const std::string& native, ScalarType type, Endian endian);

std::string GzipCompress(const std::string& data);
std::string ZlibCompress(const std::string& data);
std::string ZstdCompress(const std::string& data);

// Writes `data` to `path` (creating its parent directory); fails the test on error.
void WriteFile(FileSystem* fs, const std::string& path, const std::string& data);

// Reads the whole volume slab by slab in several slab sizes, in increasing, decreasing and shuffled
// z order, and compares every byte with `expected` (native samples).
::testing::AssertionResult ReadsVolume(VolumeSource* source, const std::string& expected);

// OpenVolumeSource for a file path, with `layout` for headerless data.
Result<std::unique_ptr<VolumeSource>> Open(FileSystem* fs, const std::string& path, const RawLayout& layout = {});

// True when `status` failed and its one-line message contains every one of `words`.
::testing::AssertionResult FailsWith(const Status& status, const std::vector<std::string>& words);

}  // namespace voxstore::testing
