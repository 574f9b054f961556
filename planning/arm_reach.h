#pragma once
/// @file
/// Whether an arm can put the hand's palm at a pose: closed-form IK (arm/arm_model.h), the joint
/// limits, and FCL collision tests of the arm's links against the world's obstacles.
///
/// Frames: W the world; B the arm's base, placed by X_WB; F the flange; H the palm, mounted on
/// the flange by X_FH (the tool). A palm pose X_WH needs the flange at
/// X_BF = X_WB⁻¹ · X_WH · X_FH⁻¹. Each arm link's shapes (fcl::Box, fcl::Cylinder, fcl::Sphere)
/// are posed by FK and tested against an OBB tree of each obstacle mesh and against obstacle
/// primitives. Mesh obstacles are surfaces: a link wholly inside a closed mesh does not touch it
/// (give solid obstacles as primitives too). The hand itself, the object and the arm's links
/// among themselves are not tested here.
///
/// Thread safety: an ArmReach is immutable after construction; its const methods may run on any
/// number of threads at once.

#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "arm/arm_model.h"
#include "model/mesh.h"
#include "model/primitive.h"
#include "planning/reach.h"

namespace planning {

/// An arm configuration that reaches a palm pose.
struct ArmSolution {
  arm::JointVector q;      ///< Within the limits; FK(q) = X_BF within 1e-8.
  Eigen::Isometry3d X_WF;  ///< The flange in W: X_WB · FK(q).
};

/// What a Reach query found on the way (all counts of IK joint vectors, joint-6 twins included).
struct ReachStats {
  int ik_solutions = 0;    ///< What the IK returned.
  int within_limits = 0;   ///< Of those, within every joint limit.
  int collision_free = 0;  ///< Of those, with no link touching an obstacle.
};

class ArmReach {
 public:
  /// Throws std::invalid_argument naming the value if X_WB or X_FH is not finite or not rigid, or
  /// an obstacle mesh is invalid (model::TriangleMesh::Validate). Empty meshes are skipped.
  ArmReach(arm::ArmModel arm, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_FH,
           const std::vector<model::TriangleMesh>& obstacle_meshes_W,
           const std::vector<model::Primitive>& obstacle_primitives_W = {});
  ~ArmReach();
  ArmReach(ArmReach&&) noexcept;
  ArmReach& operator=(ArmReach&&) noexcept;

  /// The collision-free solution within the limits that puts the palm at X_WH, nearest
  /// *q_previous (arm::NearestSolution: Euclidean joint distance, first at ties), or, when
  /// q_previous is null, the first in IK order; nullopt when there is none (out of reach, beyond
  /// the limits, or blocked by obstacles). Candidates are tested nearest first and the search
  /// stops at the first free one unless `stats` is given (then every candidate is tested and
  /// counted). Throws std::invalid_argument if q_previous does not hold 6 finite values.
  std::optional<ArmSolution> Reach(const Eigen::Isometry3d& X_WH, const Eigen::VectorXd* q_previous,
                                   ReachStats* stats = nullptr) const;

  /// A continuous motion through the palm poses `X_WH_path` (e.g. the steps of an approach):
  /// each pose by Reach(), nearest the solution of the pose before (the first nearest
  /// *q_start, or in IK order when q_start is null). nullopt as soon as a pose has no solution, or
  /// the nearest one moves some joint by more than `max_joint_step` (rad) from the one before
  /// (a jump to another configuration is not a continuous motion). Throws as Reach does, and
  /// std::invalid_argument unless max_joint_step > 0.
  std::optional<std::vector<ArmSolution>> ReachPath(
      const std::vector<Eigen::Isometry3d>& X_WH_path, const Eigen::VectorXd* q_start,
      double max_joint_step = std::numeric_limits<double>::infinity()) const;

  /// Every IK solution for X_WH within the limits and free of collisions, in IK order.
  std::vector<arm::JointVector> FreeSolutions(const Eigen::Isometry3d& X_WH) const;

  /// The indices (in arm().links()) of the links that touch an obstacle at q, in order; empty
  /// when none does. Limits are not checked. Throws std::invalid_argument unless q is finite.
  std::vector<int> CollidingLinks(const arm::JointVector& q) const;

  /// The flange pose in B that puts the palm at X_WH: X_WB⁻¹ · X_WH · X_FH⁻¹.
  Eigen::Isometry3d FlangePose(const Eigen::Isometry3d& X_WH) const;

  const arm::ArmModel& arm() const;
  const Eigen::Isometry3d& X_WB() const;
  const Eigen::Isometry3d& X_FH() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// An ArmReach as the grasp tester's ReachChecker (planning/reach.h): the joints of the nearest
/// collision-free solution.
class ArmReachChecker final : public ReachChecker {
 public:
  explicit ArmReachChecker(std::shared_ptr<const ArmReach> reach) : reach_(std::move(reach)) {}
  std::optional<Eigen::VectorXd> Reach(const Eigen::Isometry3d& X_WH,
                                       const Eigen::VectorXd* q_previous) const override {
    const std::optional<ArmSolution> s = reach_->Reach(X_WH, q_previous);
    if (!s) return std::nullopt;
    return Eigen::VectorXd(s->q);
  }
  const ArmReach& reach() const { return *reach_; }

 private:
  std::shared_ptr<const ArmReach> reach_;
};

}  // namespace planning
