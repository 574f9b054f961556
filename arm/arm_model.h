#pragma once
/// @file
/// A six-joint robot arm as data (standard Denavit–Hartenberg rows, joint limits, collision
/// shapes per link), its forward kinematics, and its closed-form inverse kinematics.
///
/// An arm lives in a folder with one file, `arm.yaml` (docs/arm.md). SI units: metres, radians.
///
/// Frames: B is the arm's base frame (for the Puma 560 at the shoulder, +z up along joint 1);
/// frame i (i = 1..6) is DH frame i, X_B(i) = A_1 ... A_i with
/// A_i = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i) and θ_i = q_i + theta_offset_i; F (the flange) is
/// frame 6. Link 0 (the base) is fixed in B; link i moves with joint i and its shapes are given in
/// frame i. A world places B (X_WB) and a tool on the flange (X_FH); neither is part of the arm.
///
/// Inverse kinematics is closed-form for the Puma geometry (Paul & Zhang 1986): α = (π/2, 0, −π/2,
/// π/2, −π/2, 0), a_1 = a_4 = a_5 = a_6 = 0, d_5 = 0, a_2 > 0 (a spherical wrist whose centre is
/// −d_6 along z_F from F). Load() rejects other geometries.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "model/mesh.h"
#include "model/shapes.h"

namespace arm {

/// Joint values q (rad), joints 1..6 in order.
using JointVector = Eigen::Matrix<double, 6, 1>;

/// One revolute joint: its standard DH row and its limits.
struct DhJoint {
  std::string name;
  double d = 0, a = 0, alpha = 0;  ///< m, m, rad.
  double theta_offset = 0;         ///< θ = q + theta_offset (rad).
  double lower = 0, upper = 0;     ///< Limits of q (rad), lower <= upper.
};

/// A rigid body of the arm and its collision shapes.
struct ArmLink {
  std::string name;
  /// A shape (centred, axis +z, in its own frame G) and its pose X_LG in the link frame L.
  struct Piece {
    model::Shape shape;
    Eigen::Isometry3d X_LG;
  };
  std::vector<Piece> pieces_L;
};

/// An immutable arm description, loaded and validated from a folder.
class ArmModel {
 public:
  static constexpr int kNumJoints = 6;
  /// FK of every IK solution must reproduce the asked pose within this (m, and rad of rotation);
  /// a candidate that does not is dropped rather than returned.
  static constexpr double kIkVerifyTol = 1e-8;
  /// WithinLimits allows this much (rad) beyond a limit, for values that went through trigonometry.
  static constexpr double kLimitTol = 1e-9;

  /// Reads dir/arm.yaml. Throws std::runtime_error naming the file, the line and the field when
  /// the folder or file is missing, the YAML is garbled, a field is unknown, missing, given twice,
  /// of the wrong type or not finite, there are not exactly 6 joints and 7 links, a lower limit
  /// exceeds its upper limit, a shape has a bad size or type, a quaternion is not of norm 1
  /// (within 1e-3), or the DH rows are not of the geometry the closed-form IK solves.
  static ArmModel Load(const std::string& dir);

  const std::string& name() const { return name_; }
  /// The folder the arm was loaded from.
  const std::string& dir() const { return dir_; }
  /// joints()[i] is joint i + 1.
  const std::vector<DhJoint>& joints() const { return joints_; }
  /// links()[0] is the base (frame B), links()[i] moves with joint i (frame i); 7 links.
  const std::vector<ArmLink>& links() const { return links_; }
  JointVector lower() const;
  JointVector upper() const;

  /// X_BF at q (limits are not applied). Throws std::invalid_argument unless q is finite.
  Eigen::Isometry3d ForwardKinematics(const JointVector& q) const;

  /// X_B(i) for i = 0..6 (7 poses: B itself, then each DH frame; the last is X_BF), the frames
  /// of links(). Throws std::invalid_argument unless q is finite.
  std::vector<Eigen::Isometry3d> LinkPoses(const JointVector& q) const;

  /// Every joint vector whose FK is X_BF (within kIkVerifyTol), in a fixed order: shoulder
  /// (X_1 ≥ 0, then < 0) × elbow (+acos, then −acos) × wrist (sin θ_5 ≥ 0, then < 0).
  /// Each joint value is moved by a multiple of 2π into its limits where possible; a joint whose
  /// range spans more than 2π (the Puma's joint 6, ±266°) can hold two such values, and then the
  /// solution is returned once with each (the smaller first), so up to 16 vectors come back for up
  /// to 8 arm configurations. When some joint fits its limits in no way, the solution is
  /// returned once with every value in (−π, π]; filter such solutions with WithinLimits.
  /// Degenerate cases, deterministic: at a wrist singularity (|sin θ_5| < 1e-9) q_4 = 0 (or the
  /// nearest limit) and joint 6 takes the whole rotation about the wrist axis, one solution per
  /// arm configuration; at a shoulder singularity (the wrist centre on the joint-1 axis offset
  /// circle) the two shoulder branches coincide and duplicates (all joints within 1e-9 rad) are
  /// dropped. An unreachable pose, or a non-finite one, gives an empty vector.
  std::vector<JointVector> InverseKinematics(const Eigen::Isometry3d& X_BF) const;

  /// Whether lower_i - tol <= q_i <= upper_i + tol for every joint (and q is finite).
  bool WithinLimits(const JointVector& q, double tol = kLimitTol) const;

  /// Every joint vector q + 2π·k (k integer per joint) that lies within the limits, in
  /// lexicographic order of the joint values; empty when some joint fits in no way. Values
  /// already within the limits are kept as they are.
  std::vector<JointVector> WrapIntoLimits(const JointVector& q) const;

 private:
  ArmModel() = default;

  std::string name_, dir_;
  std::vector<DhJoint> joints_;
  std::vector<ArmLink> links_;
};

/// The index of the solution nearest q_previous (Euclidean norm of the joint differences, no
/// wrapping: joint values are physical positions); the lowest index at ties; nullopt when
/// `solutions` is empty. Throws std::invalid_argument unless q_previous is finite.
std::optional<size_t> NearestSolution(const std::vector<JointVector>& solutions,
                                      const JointVector& q_previous);

/// Every link's collision shapes tessellated and posed in B at q (limits not applied), one grey
/// shade per link, for pictures. Deterministic.
model::TriangleMesh PosedArmMesh(const ArmModel& arm, const JointVector& q);

/// "q=[...]" with enough digits to paste into a test.
std::string ToString(const JointVector& q);

/// The folder of an arm bundled with primgrasp (data/arms/<name>) in the first of
/// model::DataDirCandidates() that holds its arm.yaml (an install's share/primgrasp, the build
/// tree's data). Throws std::runtime_error naming every folder tried when none has it.
std::string BundledArmDir(const std::string& name = "puma560");

}  // namespace arm
