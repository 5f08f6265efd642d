// What `voxstore query` prints for each (t, λ) with --stats or --json (DESIGN.md, query --json):
// one process's QueryStats, or a distributed query's totals, per-rank figures and load balance,
// plus the rasterization and compositing seconds when the query drew an --image.
// Plain functions of the figures; they own nothing. Thread safety: any thread.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "query/distributed_query.h"
#include "query/isosurface_query.h"
#include "tools/query_image.h"

namespace voxstore::tools {

// The figures of one (t, λ) on rank 0.
struct QueryFigures {
  int64_t timestep = 0;
  double iso = 0;
  query::DistributedQueryResult result;  // ranks, total and balance when distributed
  std::vector<ImageSeconds> image;       // by rank; empty without --image
};

// One JSON object (one line, no newline): `local` of one process, or under several ranks the totals with "ranks" and
// "balance". With an image, "seconds" adds "rasterization" and "compositing" (the slowest rank's
// in the totals, each rank's own in "ranks").
std::string QueryFiguresJson(const QueryFigures& f, bool distributed);

// The --stats text: one line, and under several ranks one line per rank and the balance line.
void PrintQueryFigures(std::ostream& os, const QueryFigures& f, bool distributed);

}  // namespace voxstore::tools
