// The test oracle: brute-force marching cubes over a whole in-memory volume, one cell at a time,
// with vertices deduplicated through a std::map keyed by (lower vertex, axis). It shares only
// the case table (query/marching_cubes.h, itself checked against VTK) with the library: no
// metacells, no batching, no hashing, no parallelism.
#pragma once

#include "voxstore/query.h"
#include "tests/query/test_volumes.h"

namespace voxstore::query::testing {

template <typename T>
Mesh ReferenceMarchingCubes(const Volume<T>& volume, double iso);

}  // namespace voxstore::query::testing
