// Checks on meshes for the query tests: equality up to vertex numbering, triangle order and
// rotation; closed-manifold test; surface area and Euler characteristic.
#pragma once

#include <gtest/gtest.h>

#include "voxstore/query.h"

namespace voxstore::query::testing {

// Same vertex positions (as multisets) and the same oriented triangles (as position triples, up
// to order and rotation).
::testing::AssertionResult SameMesh(const Mesh& expected, const Mesh& actual);

// Every undirected edge is used by exactly two triangles, once in each direction (closed,
// consistently oriented, manifold at edges).
::testing::AssertionResult IsClosedOrientedManifold(const Mesh& mesh);

double SurfaceArea(const Mesh& mesh);
// V − E + F (2 for a sphere).
int64_t EulerCharacteristic(const Mesh& mesh);

}  // namespace voxstore::query::testing
