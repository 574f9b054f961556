#pragma once
/// @file
/// The arm's part in grasp testing: whether an arm can hold the palm at a pose.

#include <Eigen/Geometry>
#include <optional>

namespace planning {

/// Answers "can the arm put the palm frame H at X_WH without its links hitting anything?".
/// The grasp tester asks it at the start pose, at every step of the approach (passing the
/// previous answer, so an implementation can prefer the nearest solution and the motion stays
/// continuous) and at the final grasp. Implementations must be thread-safe (Reach is called
/// concurrently from the planner's threads) and deterministic.
class ReachChecker {
 public:
  virtual ~ReachChecker() = default;
  /// Joint values (rad) that reach X_WH collision-free, the one nearest `q_previous` when it is
  /// not null; nullopt when none does (out of reach, outside the joint limits, or colliding).
  virtual std::optional<Eigen::VectorXd> Reach(const Eigen::Isometry3d& X_WH,
                                               const Eigen::VectorXd* q_previous) const = 0;
};

}  // namespace planning
