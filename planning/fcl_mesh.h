#pragma once
/// @file
/// A triangle mesh as an FCL bounding-volume tree, for the planner's collision and distance
/// queries (and for tests and benchmarks that make the same queries).

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/bvh/detail/BV_fitter.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/math/bv/OBBRSS.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/mesh.h"

namespace planning {

/// The BV tree of `mesh` (vertices shared between triangles, local AABB computed); null for a
/// mesh without triangles. BV: fcl::OBBRSSd for distance queries; fcl::OBBd for primitive-versus-
/// mesh collision tests (FCL fits a primitive's OBB exactly and cheaply, an OBBRSS by an
/// eigen-decomposition on every call).
/// `fitter`, when given, fits the tree's bounding volumes in place of FCL's own.
template <class BV>
std::shared_ptr<fcl::BVHModel<BV>> MeshBvh(
    const model::TriangleMesh& mesh,
    std::shared_ptr<fcl::detail::BVFitterBase<BV>> fitter = nullptr) {
  if (mesh.triangles.empty()) return nullptr;
  auto bvh = std::make_shared<fcl::BVHModel<BV>>();
  if (fitter) bvh->bv_fitter = fitter;
  const std::vector<fcl::Vector3d> v(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> t;
  t.reserve(mesh.triangles.size());
  for (const auto& f : mesh.triangles) t.emplace_back(f[0], f[1], f[2]);
  bvh->beginModel(static_cast<int>(t.size()), static_cast<int>(v.size()));
  bvh->addSubModel(v, t);
  bvh->endModel();
  bvh->computeLocalAABB();
  if (fitter) bvh->bv_fitter = std::make_shared<fcl::detail::BVFitter<BV>>();  // FCL's again
  return bvh;
}

namespace internal {

// FCL's OBBRSS fitter, keeping the OBB of every volume it fits, in the order asked.
class RecordingFitter final : public fcl::detail::BVFitterBase<fcl::OBBRSSd> {
 public:
  void set(fcl::Vector3d* v, fcl::Triangle* t, fcl::BVHModelType type) override {
    fcl_.set(v, t, type);
  }
  void set(fcl::Vector3d* v, fcl::Vector3d* prev, fcl::Triangle* t,
           fcl::BVHModelType type) override {
    fcl_.set(v, prev, t, type);
  }
  fcl::OBBRSSd fit(unsigned int* primitives, int count) override {
    const fcl::OBBRSSd bv = fcl_.fit(primitives, count);
    fitted.push_back(bv.obb);
    return bv;
  }
  void clear() override { fcl_.clear(); }
  std::vector<fcl::OBBd> fitted;

 private:
  fcl::detail::BVFitter<fcl::OBBRSSd> fcl_;
};

// Gives back the OBBs a RecordingFitter kept, in order.
class ReplayFitter final : public fcl::detail::BVFitterBase<fcl::OBBd> {
 public:
  explicit ReplayFitter(std::vector<fcl::OBBd> fitted) : fitted_(std::move(fitted)) {}
  void set(fcl::Vector3d*, fcl::Triangle*, fcl::BVHModelType) override {}
  void set(fcl::Vector3d*, fcl::Vector3d*, fcl::Triangle*, fcl::BVHModelType) override {}
  fcl::OBBd fit(unsigned int*, int) override {
    if (next_ >= fitted_.size()) {
      throw std::logic_error("MeshBvhPair: the OBB tree asked for more volumes than the " +
                             std::to_string(fitted_.size()) + " of the OBBRSS tree");
    }
    return fitted_[next_++];
  }
  void clear() override {}
  size_t used() const { return next_; }
  size_t size() const { return fitted_.size(); }

 private:
  std::vector<fcl::OBBd> fitted_;
  size_t next_ = 0;
};

}  // namespace internal

/// Both trees of `mesh` (null for none) for little more than the OBBRSS tree's price. FCL fits an
/// OBBRSS's OBB as it fits an OBB (the same covariance, axes, centre and extents) and splits both
/// trees along that OBB's first axis at the same mean, so the two trees have the same nodes: the
/// OBB tree is built on the OBBs fitted for the OBBRSS tree, in the order its build asks for them,
/// instead of fitting each again (covariance and eigenvectors of its triangles). The same tree as
/// MeshBvh<fcl::OBBd> gives, node for node (a test checks it).
struct MeshBvhs {
  std::shared_ptr<fcl::BVHModel<fcl::OBBd>> obb;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> obbrss;
};
inline MeshBvhs MeshBvhPair(const model::TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return {};
  auto recorder = std::make_shared<internal::RecordingFitter>();
  MeshBvhs out;
  out.obbrss = MeshBvh<fcl::OBBRSSd>(mesh, recorder);
  auto replay = std::make_shared<internal::ReplayFitter>(std::move(recorder->fitted));
  out.obb = MeshBvh<fcl::OBBd>(mesh, replay);
  if (replay->used() != replay->size()) {
    throw std::logic_error("MeshBvhPair: the OBB tree used " + std::to_string(replay->used()) +
                           " of the OBBRSS tree's " + std::to_string(replay->size()) + " volumes");
  }
  return out;
}

}  // namespace planning
