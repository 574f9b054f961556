#pragma once
/// @file
/// A triangle mesh as an FCL bounding-volume tree, for the planner's collision and distance
/// queries (and for tests and benchmarks that make the same queries).

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/math/bv/OBBRSS.h>

#include <memory>
#include <vector>

#include "model/mesh.h"

namespace planning {

/// The BV tree of `mesh` (vertices shared between triangles, local AABB computed); null for a
/// mesh without triangles. BV: fcl::OBBRSSd for distance queries; fcl::OBBd for primitive-versus-
/// mesh collision tests (FCL fits a primitive's OBB exactly and cheaply, an OBBRSS by an
/// eigen-decomposition on every call).
template <class BV>
std::shared_ptr<fcl::BVHModel<BV>> MeshBvh(const model::TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return nullptr;
  auto bvh = std::make_shared<fcl::BVHModel<BV>>();
  const std::vector<fcl::Vector3d> v(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> t;
  t.reserve(mesh.triangles.size());
  for (const auto& f : mesh.triangles) t.emplace_back(f[0], f[1], f[2]);
  bvh->beginModel(static_cast<int>(t.size()), static_cast<int>(v.size()));
  bvh->addSubModel(v, t);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

}  // namespace planning
