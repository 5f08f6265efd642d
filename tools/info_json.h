// The JSON of `voxstore info --json`, shared by `info` and the server's describe and histogram
// endpoints (DESIGN.md: the API uses the CLI's --json keys).
// Thread safety: plain functions.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "voxstore/store.h"

namespace voxstore::tools {

// One step's entry of "timesteps": its Table 4.1 figures and the ingest's extra figures.
nlohmann::json StepJson(const TimeStepEntry& entry);

// The store-wide keys (dims, type, spacing, ... store_bytes) with an empty "timesteps" array.
nlohmann::json StoreInfoJson(const StoreInfo& info);

// One step of StoreInfo::steps as "timesteps" lists it: StepJson plus its files and bytes.
nlohmann::json StepInfoJson(const StepInfo& step, bool partitioned);

// The histogram as `info --histogram --json` shows it.
nlohmann::json HistogramJson(const StepHistogram& histogram);

}  // namespace voxstore::tools
