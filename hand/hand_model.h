#pragma once
/// @file
/// A robot hand as data, and its forward kinematics.
///
/// A hand lives in a folder with two files: `hand.urdf` (links, joints, limits,
/// couplings as URDF
/// `<mimic>`, collision primitives) and `grasp.yaml` (the palm frame H, the
/// DOFs, the fingers and their tips, breakaway, preshapes, which links may make
/// contact, materials). docs/hand.md gives both formats. SI units: metres,
/// radians.
///
/// Frames: H is the palm frame (origin at the palm centre on the palm face, +z
/// the approach direction out of the palm, +x toward the thumb). Each link L
/// has the frame of the joint that carries it; the root link's frame is related
/// to H by grasp.yaml's palm_frame. Every pose this module returns is X_HL, and
/// every point p_H.
///
/// Order: links() is the URDF tree in depth-first order from the root (children
/// of a link in the order of their joints' names), so links()[0] is the root
/// and joints()[k] carries links()[k + 1].

#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "model/mesh.h"
#include "model/shapes.h"

namespace hand {

/// A rigid body of the hand.
struct Link {
  std::string name;
  /// The closed collision surface in the link frame L: the union of
  /// `convex_pieces_L` (metres).
  model::TriangleMesh collision_L;
  /// The same surface as closed convex pieces, one per URDF `<collision>`, for
  /// convex-convex collision checkers (e.g. fcl::Convex).
  std::vector<model::TriangleMesh> convex_pieces_L;
  /// The same pieces as the URDF's primitives: shape (centred, axis +z, in its frame G) and X_LG,
  /// for collision checkers with exact primitive tests (e.g. fcl::Box, fcl::Cylinder).
  struct Piece {
    model::Shape shape;
    Eigen::Isometry3d X_LG;
  };
  std::vector<Piece> pieces_L;
  /// Material name for friction lookups, e.g. "plastic" or "rubber".
  std::string material;
  /// Whether a contact on this link counts toward the grasp (a touch by another
  /// link is a collision).
  bool can_contact = false;
  /// The joint that carries this link (its index in joints()), or -1 for the
  /// root.
  int parent_joint = -1;
};

/// A joint between two links. The child link frame is the joint frame J rotated
/// by q about axis_J, so X_PC(q) = X_PJ * AngleAxis(q, axis_J) (revolute), or
/// moved by q along it, X_PC(q) = X_PJ * Translation(q * axis_J) (prismatic).
struct Joint {
  enum class Type { kRevolute, kFixed, kPrismatic };
  std::string name, parent, child;
  /// The joint frame J in the parent link frame P (the URDF `<origin>`).
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  /// Unit rotation (revolute) or translation (prismatic) axis in J; zero for
  /// fixed joints.
  Eigen::Vector3d axis_J = Eigen::Vector3d::Zero();
  /// Limits (rad, or m for prismatic joints); both 0 for fixed joints.
  double lower = 0, upper = 0;
  /// The URDF `<limit effort>`: the most torque (N·m) or force (N) its drive
  /// applies; 0 when the file gives none.
  double effort = 0;
  Type type = Type::kFixed;
  /// Whether the joint moves (revolute or prismatic).
  bool moves() const { return type != Type::kFixed; }
  /// The joint this one mimics (index in joints()), or -1: q = multiplier *
  /// q[mimic_of] + offset.
  int mimic_of = -1;
  double multiplier = 1, offset = 0;
  /// Indices in links() of `parent` and `child`.
  int parent_link = -1, child_link = -1;
};

/// A finger: a proximal joint driven by a DOF (or mimicking one) and a distal
/// joint coupled to it, or a single joint (a parallel jaw's prismatic finger:
/// distal_joint -1, the tip link carried rigidly by the proximal joint).
struct Finger {
  std::string name;
  int proximal_joint = -1;  ///< Index in joints().
  /// Index in joints(), mimicking proximal_joint; -1 for a one-joint finger.
  int distal_joint = -1;
  int tip_link = -1;        ///< Index in links().
  /// The fingertip point T in the frame of tip_link (m).
  Eigen::Vector3d p_LT = Eigen::Vector3d::Zero();
  /// q_distal = distal_ratio * q_proximal while the finger closes freely (1/3
  /// on the Barrett hand).
  double distal_ratio = 1;
};

/// One actuated degree of freedom.
struct Dof {
  std::string name;
  int joint = -1;  ///< The master joint this DOF drives (index in joints()).
  double lower = 0, upper = 0;  ///< The master joint's limits (rad).
};

/// Joint values for every joint, in joints() order (fixed joints 0), in rad
/// (m for prismatic joints).
struct HandState {
  Eigen::VectorXd q;
  /// "q=[...]" with enough digits to paste into a test.
  std::string ToString() const;
};

/// The most links (and joints) a hand.urdf may have: a hand has a few dozen; the tree is walked
/// recursively, so a hostile chain of thousands is refused rather than followed.
inline constexpr size_t kMaxHandLinks = 256;

/// An immutable hand description (but for SetLinkMaterial), loaded and
/// validated from a folder.
class HandModel {
 public:
  /// Reads dir/hand.urdf and dir/grasp.yaml. Throws std::runtime_error naming
  /// the file and the element or field (and the YAML line) when a file is
  /// missing or unreadable, a link or joint it names does not exist, mimics
  /// form a cycle, a lower limit exceeds its upper limit, a preshape value lies
  /// outside its DOF's limits, a field is unknown, missing or of the wrong
  /// type.
  static HandModel Load(const std::string& dir);

  const std::string& name() const { return name_; }
  /// The folder the hand was loaded from.
  const std::string& dir() const { return dir_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<Dof>& dofs() const { return dofs_; }
  const std::vector<Finger>& fingers() const { return fingers_; }
  /// Preshape name -> DOF values (dofs() order), sorted by name.
  const std::map<std::string, Eigen::VectorXd>& preshapes() const {
    return preshapes_;
  }
  /// The DOF values of a preshape; throws std::invalid_argument naming the
  /// known preshapes.
  Eigen::VectorXd Preshape(const std::string& name) const;
  /// Index in links() / joints() / dofs(); throws std::invalid_argument naming
  /// the known ones.
  int LinkIndex(const std::string& name) const;
  int JointIndex(const std::string& name) const;
  int DofIndex(const std::string& name) const;
  /// Whether a blocked proximal link lets its distal link keep closing.
  bool breakaway() const { return breakaway_; }
  /// Whether every finger is a single prismatic joint (a parallel-jaw gripper):
  /// the planner then uses the two-finger rules and the `open` preshape.
  bool parallel_jaw() const;
  /// The pose of H in the root link frame R (grasp.yaml palm_frame).
  const Eigen::Isometry3d& X_RH() const { return X_RH_; }
  /// The materials SetLinkMaterial accepts (grasp.yaml materials.options).
  const std::vector<std::string>& material_options() const {
    return material_options_;
  }
  /// Gives `material` to every link whose material grasp.yaml does not fix
  /// (e.g. "rubber" for
  /// --hand-material). Throws std::invalid_argument unless it is one of
  /// material_options().
  void SetLinkMaterial(const std::string& material);

 private:
  HandModel() = default;
  void ReadUrdf(const std::string& urdf_path);
  void ReadGraspYaml(const std::string& yaml_path,
                     const std::string& urdf_path);

  std::string name_, dir_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<Dof> dofs_;
  std::vector<Finger> fingers_;
  std::map<std::string, Eigen::VectorXd> preshapes_;
  bool breakaway_ = false;
  Eigen::Isometry3d X_RH_ = Eigen::Isometry3d::Identity();
  std::vector<std::string> material_options_;
  std::vector<bool> material_fixed_;  // per link: grasp.yaml gives its material
};

/// Joint values from DOF values (dofs() order): each DOF is clamped to its
/// limits and sets its master joint; every mimic joint gets multiplier *
/// q[master] + offset, clamped to its own limits; fixed joints get 0. Throws
/// std::invalid_argument if the size differs from dofs().size() or a value is
/// not finite.
HandState StateFromDofs(const HandModel& hand, const Eigen::VectorXd& dofs);

/// X_HL for every link (links() order) at any joint vector: each moving joint
/// value is clamped to its limits; mimic relations are NOT re-applied (the
/// planner moves distal joints on their own during breakaway). Throws
/// std::invalid_argument if q has the wrong size or is not finite.
std::vector<Eigen::Isometry3d> LinkPoses(const HandModel& hand,
                                         const HandState& state);

/// X_PC, the joint's child link frame in its parent link frame, at joint value
/// q (clamped to the joint's limits; a fixed joint gives X_PJ): the very
/// transform LinkPoses composes, so X_HL[child] == X_HL[parent] *
/// JointTransform(joint, q[j]) bit for bit.
Eigen::Isometry3d JointTransform(const Joint& joint, double q);

/// The fingertip point p_HT of every finger (fingers() order), at the same
/// clamped state.
std::vector<Eigen::Vector3d> FingertipPoints(const HandModel& hand,
                                             const HandState& state);

/// For a parallel jaw, the DOF values at which the fingertips are `opening`
/// apart along x_H: the distance is linear in the prismatic DOFs, so they are
/// interpolated between their lower and upper limits, then clamped. Any other
/// hand, or opening <= 0: `preshape` unchanged.
Eigen::VectorXd JawOpeningDofs(const HandModel& hand, const Eigen::VectorXd& preshape,
                               double opening);

/// Every link's collision mesh posed in H, one colour per link (fingers in
/// distinct hues, shades lighter toward the tips, the root grey).
/// Deterministic.
model::TriangleMesh PosedHandMesh(const HandModel& hand,
                                  const HandState& state);

/// The folder of a hand bundled with primgrasp (data/hands/NAME: "barrett",
/// "franka", "robotiq_2f85") in the first of model::DataDirCandidates() that
/// holds its hand.urdf (an install's share/primgrasp, the build tree's data).
/// Throws std::runtime_error naming every folder tried when none has it.
std::string BundledHandDir(const std::string& name = "barrett");

/// The names of the bundled hands, sorted.
std::vector<std::string> BundledHandNames();

/// What --hand NAME|DIR means: "" the bundled Barrett hand; a bundled name
/// (BundledHandNames()) that hand's folder, unless a folder of that name
/// exists; anything else the folder itself (HandModel::Load reports a missing
/// one).
std::string ResolveHandDir(const std::string& name_or_dir);

}  // namespace hand
