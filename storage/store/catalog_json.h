// catalog.json <-> values (docs/store_format.md, "catalog.json"). Internal to storage/store: the
// Catalog is the only user; nlohmann-json stays out of every header.
// Thread safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include "voxstore/status.h"
#include "storage/store/catalog.h"

namespace voxstore {

struct CatalogContents {
  StoreDescription description;
  std::vector<TimeStepEntry> steps;  // by increasing timestep
};

// The JSON text of catalog.json (pretty-printed, ending in a newline).
std::string CatalogToJson(const CatalogContents& contents);

// Parses and validates catalog.json; errors are one line starting with `path`, naming the field:
// "<path>: field 'timesteps[2].data_bytes' must be a non-negative integer".
Result<CatalogContents> CatalogFromJson(const std::string& text, const std::string& path);

}  // namespace voxstore
