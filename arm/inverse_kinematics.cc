// Closed-form inverse kinematics of a Puma-type arm (Paul & Zhang 1986): the wrist centre fixes
// joints 1-3 (shoulder left/right, elbow up/down), the remaining rotation fixes joints 4-6 as
// Z-Y-Z Euler angles (wrist flip). The derivation is in docs/arm.md.

#include <algorithm>
#include <cmath>

#include "arm/arm_model.h"
#include "arm/dh.h"

namespace arm {
namespace internal {
namespace {

// Below this |sin θ5| the wrist axes 4 and 6 are treated as aligned.
constexpr double kSingularWrist = 1e-9;
// How far past full stretch (cos of the elbow angle beyond ±1) roundoff may take a reachable pose.
constexpr double kStretchTol = 1e-9;
// Two solutions closer than this (rad, every joint) are one.
constexpr double kSameSolution = 1e-9;

double Wrap(double angle) { return std::remainder(angle, 2 * M_PI); }

bool PoseMatches(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b, double tol) {
  if ((X_a.translation() - X_b.translation()).norm() > tol) return false;
  return Eigen::AngleAxisd(X_a.linear().transpose() * X_b.linear()).angle() <= tol;
}

}  // namespace
}  // namespace internal

std::vector<JointVector> ArmModel::InverseKinematics(const Eigen::Isometry3d& X_BF) const {
  using internal::DhTransform;
  std::vector<JointVector> out;
  if (!X_BF.matrix().allFinite()) return out;
  const std::vector<DhJoint>& J = joints_;
  const double a2 = J[1].a, a3 = J[2].a, d4 = J[3].d;
  const double d23 = J[1].d + J[2].d;  // both along the parallel axes of joints 2 and 3
  const Eigen::Matrix3d R_BF = X_BF.linear();
  // The wrist centre, in frame 0 moved up by d1.
  const Eigen::Vector3d p =
      X_BF.translation() - J[5].d * R_BF.col(2) - Eigen::Vector3d(0, 0, J[0].d);

  // In frame 1 the wrist centre is (X1, Y1, d23) with X1 = a2 c2 + a3 c23 - d4 s23 and
  // Y1 = a2 s2 + a3 s23 + d4 c23; frame 0 sees (X1, -d23) turned by θ1 about z, and Y1 as height.
  const double x1_squared = p.x() * p.x() + p.y() * p.y() - d23 * d23;
  const double scale = std::max(1.0, p.squaredNorm());
  if (x1_squared < -internal::kStretchTol * scale) return out;
  const double x1_abs = std::sqrt(std::max(0.0, x1_squared));
  const double y1 = p.z();
  const double rho = std::hypot(a3, d4), phi = std::atan2(d4, a3);

  std::vector<JointVector> raw;
  for (const double shoulder : {1.0, -1.0}) {
    const double x1 = shoulder * x1_abs;
    const double theta1 = std::atan2(p.y(), p.x()) - std::atan2(-d23, x1);
    // |(X1, Y1)|² = a2² + a3² + d4² + 2 a2 (a3 c3 - d4 s3), and a3 c3 - d4 s3 = ρ cos(θ3 + φ).
    const double c = (x1 * x1 + y1 * y1 - a2 * a2 - rho * rho) / (2 * a2 * rho);
    if (std::abs(c) > 1 + internal::kStretchTol) continue;
    const double bend = std::acos(std::clamp(c, -1.0, 1.0));
    for (const double elbow : {1.0, -1.0}) {
      const double theta3 = elbow * bend - phi;
      const double A = a2 + a3 * std::cos(theta3) - d4 * std::sin(theta3);
      const double B = a3 * std::sin(theta3) + d4 * std::cos(theta3);
      const double theta2 = std::atan2(y1, x1) - std::atan2(B, A);
      JointVector q = JointVector::Zero();
      q[0] = theta1 - J[0].theta_offset;
      q[1] = theta2 - J[1].theta_offset;
      q[2] = theta3 - J[2].theta_offset;
      const Eigen::Matrix3d R_B3 =
          (DhTransform(J[0], q[0]) * DhTransform(J[1], q[1]) * DhTransform(J[2], q[2])).linear();
      // R_36 = Rz(θ4) Ry(-θ5) Rz(θ6): third column (-c4 s5, -s4 s5, c5), third row
      // (s5 c6, -s5 s6, c5).
      const Eigen::Matrix3d M = R_B3.transpose() * R_BF;
      const double s5_abs = std::hypot(M(0, 2), M(1, 2));
      if (s5_abs < internal::kSingularWrist) {
        // Axes 4 and 6 line up: q4 = 0 (or its nearest limit), joint 6 takes the whole turn.
        q[3] = std::clamp(0.0, J[3].lower, J[3].upper);
        const double theta4 = q[3] + J[3].theta_offset;
        const double theta5 = std::atan2(s5_abs, M(2, 2));  // 0 or π
        const Eigen::Matrix3d N = Eigen::AngleAxisd(theta5, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(-theta4, Eigen::Vector3d::UnitZ()) * M;
        q[4] = theta5 - J[4].theta_offset;
        q[5] = std::atan2(N(1, 0), N(0, 0)) - J[5].theta_offset;
        raw.push_back(q);
        continue;
      }
      for (const double wrist : {1.0, -1.0}) {
        q[3] = std::atan2(-wrist * M(1, 2), -wrist * M(0, 2)) - J[3].theta_offset;
        q[4] = std::atan2(wrist * s5_abs, M(2, 2)) - J[4].theta_offset;
        q[5] = std::atan2(-wrist * M(2, 1), wrist * M(2, 0)) - J[5].theta_offset;
        raw.push_back(q);
      }
    }
  }

  for (JointVector q : raw) {
    for (int i = 0; i < kNumJoints; ++i) q[i] = internal::Wrap(q[i]);
    if (!internal::PoseMatches(ForwardKinematics(q), X_BF, kIkVerifyTol)) continue;
    std::vector<JointVector> variants = WrapIntoLimits(q);
    if (variants.empty()) variants.push_back(q);
    for (const JointVector& v : variants) {
      const bool seen = std::any_of(out.begin(), out.end(), [&](const JointVector& o) {
        return (o - v).cwiseAbs().maxCoeff() < internal::kSameSolution;
      });
      if (!seen) out.push_back(v);
    }
  }
  return out;
}

}  // namespace arm
