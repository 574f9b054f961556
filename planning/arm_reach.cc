#include "planning/arm_reach.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cone.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "model/overloaded.h"
#include "model/pose.h"
#include "planning/fcl_mesh.h"

namespace planning {
namespace internal {
namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

// The FCL twin of a shape primitive (same conventions: centred, axis +z, box full sides).
Geometry FclShape(const model::Shape& shape) {
  return std::visit(
      model::Overloaded{
          [](const model::Sphere& s) -> Geometry {
            return std::make_shared<fcl::Sphered>(s.radius());
          },
          [](const model::Cylinder& c) -> Geometry {
            return std::make_shared<fcl::Cylinderd>(c.radius(), c.height());
          },
          [](const model::Cone& c) -> Geometry {
            return std::make_shared<fcl::Coned>(c.radius(), c.height());
          },
          [](const model::Box& b) -> Geometry { return std::make_shared<fcl::Boxd>(b.size()); }},
      shape);
}

void CheckRigid(const Eigen::Isometry3d& X, const std::string& name) {
  const Eigen::Matrix3d R = X.linear();
  if (!X.matrix().allFinite() || !(R.transpose() * R).isIdentity(1e-9) || R.determinant() < 0) {
    throw std::invalid_argument("ArmReach: " + name + " must be a finite rigid pose; got " +
                                model::ToString(X));
  }
}

}  // namespace
}  // namespace internal

struct ArmReach::Impl {
  // An obstacle: its FCL geometry, its pose in W, and its bounds in W for a cheap first test.
  struct Obstacle {
    internal::Geometry geometry;
    Eigen::Isometry3d X_WO;
    Eigen::AlignedBox3d box_W;
  };
  // A shape of a link: FCL geometry, pose in the link frame, and a bounding radius about it.
  struct Piece {
    int link;
    internal::Geometry geometry;
    Eigen::Isometry3d X_LG;
    double radius;
  };

  arm::ArmModel arm;
  Eigen::Isometry3d X_WB, X_FH, X_BW, X_HF;
  std::vector<Obstacle> obstacles;
  std::vector<Piece> pieces;

  explicit Impl(arm::ArmModel a) : arm(std::move(a)) {}

  // The link indices touching an obstacle at q; with `first_only`, at most the first one.
  std::vector<int> Colliding(const arm::JointVector& q, bool first_only) const {
    std::vector<int> hits;
    const std::vector<Eigen::Isometry3d> X_BL = arm.LinkPoses(q);
    const fcl::CollisionRequestd request;
    for (const Piece& piece : pieces) {
      if (!hits.empty() && hits.back() == piece.link) continue;
      const Eigen::Isometry3d X_WG = X_WB * X_BL[piece.link] * piece.X_LG;
      const Eigen::Vector3d c = X_WG.translation();
      for (const Obstacle& o : obstacles) {
        if (o.box_W.exteriorDistance(c) > piece.radius) continue;
        fcl::CollisionResultd result;
        fcl::collide(piece.geometry.get(), X_WG, o.geometry.get(), o.X_WO, request, result);
        if (result.isCollision()) {
          hits.push_back(piece.link);
          break;
        }
      }
      if (first_only && !hits.empty()) break;
    }
    return hits;
  }

  std::vector<arm::JointVector> WithinLimits(const Eigen::Isometry3d& X_WH,
                                             ReachStats* stats) const {
    const std::vector<arm::JointVector> all = arm.InverseKinematics(X_BW * X_WH * X_HF);
    std::vector<arm::JointVector> ok;
    std::copy_if(all.begin(), all.end(), std::back_inserter(ok),
                 [&](const arm::JointVector& q) { return arm.WithinLimits(q); });
    if (stats) {
      stats->ik_solutions = static_cast<int>(all.size());
      stats->within_limits = static_cast<int>(ok.size());
      stats->collision_free = 0;
    }
    return ok;
  }
};

ArmReach::ArmReach(arm::ArmModel arm, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_FH,
                   const std::vector<model::TriangleMesh>& obstacle_meshes_W,
                   const std::vector<model::Primitive>& obstacle_primitives_W)
    : impl_(std::make_unique<Impl>(std::move(arm))) {
  internal::CheckRigid(X_WB, "X_WB");
  internal::CheckRigid(X_FH, "X_FH");
  Impl& im = *impl_;
  im.X_WB = X_WB;
  im.X_FH = X_FH;
  im.X_BW = X_WB.inverse();
  im.X_HF = X_FH.inverse();
  for (size_t i = 0; i < obstacle_meshes_W.size(); ++i) {
    const model::TriangleMesh& mesh = obstacle_meshes_W[i];
    mesh.Validate("ArmReach: obstacle mesh " + std::to_string(i));
    if (mesh.empty()) continue;
    im.obstacles.push_back(
        {MeshBvh<fcl::OBBd>(mesh), Eigen::Isometry3d::Identity(), mesh.Bounds()});
  }
  for (const model::Primitive& p : obstacle_primitives_W) {
    internal::CheckRigid(p.X_WP, "obstacle primitive '" + p.name + "' X_WP");
    const double r = model::BoundingRadius(p.shape);
    const Eigen::Vector3d c = p.X_WP.translation();
    im.obstacles.push_back(
        {internal::FclShape(p.shape), p.X_WP,
         Eigen::AlignedBox3d(c - Eigen::Vector3d::Constant(r), c + Eigen::Vector3d::Constant(r))});
  }
  const auto& links = im.arm.links();
  for (size_t l = 0; l < links.size(); ++l) {
    for (const auto& piece : links[l].pieces_L) {
      im.pieces.push_back({static_cast<int>(l), internal::FclShape(piece.shape), piece.X_LG,
                           model::BoundingRadius(piece.shape)});
    }
  }
}

ArmReach::~ArmReach() = default;
ArmReach::ArmReach(ArmReach&&) noexcept = default;
ArmReach& ArmReach::operator=(ArmReach&&) noexcept = default;

std::optional<ArmSolution> ArmReach::Reach(const Eigen::Isometry3d& X_WH,
                                           const Eigen::VectorXd* q_previous,
                                           ReachStats* stats) const {
  arm::JointVector previous = arm::JointVector::Zero();
  if (q_previous) {
    if (q_previous->size() != arm::ArmModel::kNumJoints || !q_previous->allFinite()) {
      throw std::invalid_argument("ArmReach::Reach: q_previous must hold 6 finite values; got " +
                                  std::to_string(q_previous->size()) + " values");
    }
    previous = *q_previous;
  }
  const std::vector<arm::JointVector> candidates = impl_->WithinLimits(X_WH, stats);
  // Nearest first (stable: IK order at ties, and IK order throughout without q_previous).
  std::vector<size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  if (q_previous) {
    std::vector<double> distance;
    for (const auto& q : candidates) distance.push_back((q - previous).norm());
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return distance[a] < distance[b]; });
  }
  std::optional<ArmSolution> best;
  for (size_t i : order) {
    if (!impl_->Colliding(candidates[i], /*first_only=*/true).empty()) continue;
    if (!best)
      best = ArmSolution{candidates[i], impl_->X_WB * impl_->arm.ForwardKinematics(candidates[i])};
    if (!stats) break;
    ++stats->collision_free;
  }
  return best;
}

std::optional<std::vector<ArmSolution>> ArmReach::ReachPath(
    const std::vector<Eigen::Isometry3d>& X_WH_path, const Eigen::VectorXd* q_start,
    double max_joint_step) const {
  if (!(max_joint_step > 0)) {
    throw std::invalid_argument("ArmReach::ReachPath: max_joint_step must be > 0; got " +
                                std::to_string(max_joint_step));
  }
  std::vector<ArmSolution> path;
  Eigen::VectorXd previous;
  const Eigen::VectorXd* last = q_start;
  for (const Eigen::Isometry3d& X_WH : X_WH_path) {
    const std::optional<ArmSolution> s = Reach(X_WH, last);
    if (!s) return std::nullopt;
    if (last && ((s->q - *last).cwiseAbs().maxCoeff() > max_joint_step)) return std::nullopt;
    path.push_back(*s);
    previous = s->q;
    last = &previous;
  }
  return path;
}

std::vector<arm::JointVector> ArmReach::FreeSolutions(const Eigen::Isometry3d& X_WH) const {
  std::vector<arm::JointVector> free;
  for (const auto& q : impl_->WithinLimits(X_WH, nullptr)) {
    if (impl_->Colliding(q, /*first_only=*/true).empty()) free.push_back(q);
  }
  return free;
}

std::vector<int> ArmReach::CollidingLinks(const arm::JointVector& q) const {
  if (!q.allFinite()) {
    throw std::invalid_argument("ArmReach::CollidingLinks: q must be finite; got " +
                                arm::ToString(q));
  }
  return impl_->Colliding(q, /*first_only=*/false);
}

Eigen::Isometry3d ArmReach::FlangePose(const Eigen::Isometry3d& X_WH) const {
  return impl_->X_BW * X_WH * impl_->X_HF;
}

const arm::ArmModel& ArmReach::arm() const { return impl_->arm; }
const Eigen::Isometry3d& ArmReach::X_WB() const { return impl_->X_WB; }
const Eigen::Isometry3d& ArmReach::X_FH() const { return impl_->X_FH; }

}  // namespace planning
