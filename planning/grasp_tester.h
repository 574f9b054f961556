#pragma once
/// @file
/// Executes one grasp candidate (Miller et al. 2003, Section V) against an object mesh and
/// obstacles with FCL: place the hand in its preshape at the start pose (discard on collision),
/// move along the approach (+z_H) until a contact stops it, close the fingers (couplings,
/// breakaway) until contacts or joint limits stop every link, back off along -z_H when the fingers
/// were blocked by an obstacle before reaching the object, then find the contacts and score them
/// with the Ferrari–Canny epsilon (planning/quality.h).
///
/// Motion is checked with FCL collision queries in steps that move no point of the hand by more
/// than `max_step`, and the first colliding step is bisected until the gap is below
/// `contact_tolerance`: the hand stops touching, never inside. The queries test each link's URDF
/// primitives (fcl::Box, fcl::Cylinder, fcl::Sphere) against an OBB tree of the object mesh: near a
/// face that is about 100 times faster than FCL's mesh-versus-mesh test, and FCL's mesh distance
/// is slower still at range, so distance is asked only for the contacts at the end.
/// Finger–finger and finger–palm contacts are not modelled.
/// Frames: W is the scene frame of the object mesh and obstacles; H is the palm frame.

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "model/mesh.h"
#include "model/voxels.h"
#include "planning/grasp_generation.h"
#include "planning/quality.h"
#include "planning/reach.h"

namespace planning {

struct TesterOptions {
  double contact_tolerance = 5e-4;  ///< m: motions stop less than this from a contact.
  double touch_distance = 1e-3;     ///< m: a link this close to the object is in contact with it.
  double max_travel = 0.4;          ///< m: the approach gives up after moving this far.
  double backoff_step = 4e-3;       ///< m: GraspIt's back-off step.
  int max_backoffs = 20;            ///< GraspIt's limit.
  /// m: the longest step of any point of the hand between collision checks; shorter than the
  /// thinnest link (19 mm) so no step jumps over anything that thick or thicker.
  double max_step = 5e-3;
  int friction_edges = 8;      ///< Friction-cone edges for the quality measure.
  bool compute_volume = true;  ///< Also the 6-D hull volume (used to break epsilon ties).
  /// Also the lift along the scene's up_W when it has one (QualityResult::lift; the whole hull, as
  /// the volume needs).
  bool compute_lift = true;
  /// Threads (>= 1) to build the object's two bounding-volume trees side by side (they do not
  /// depend on it); the planner passes its own count.
  int threads = 1;
  /// Exact shortcuts: skip the FCL collision queries of pieces 1 mm or more from a mesh's root
  /// box, start the contacts' distance queries at a bound just above touch_distance, and (in
  /// CrossCheckAndRank) take a check that did not rest on the bare scene's left-out obstacles as
  /// its own bare check. Results are the same either way (the tests compare both); false only
  /// for those tests.
  bool shortcuts = true;
  bool IsValid(std::string* error) const;
};

/// Why a grasp was not evaluated.
enum class Outcome {
  kEvaluated,         ///< At least one link touches the object: contacts were scored.
  kCollisionAtStart,  ///< The preshaped hand collides at the start pose.
  kNoContact,         ///< The hand closed without touching the object.
  kBlocked,           ///< Obstacles blocked the fingers through every back-off step.
  kUnreachable,  ///< The arm cannot hold the hand at the start, along the approach or at the end.
};
/// "evaluated", "collision_at_start", "no_contact", "blocked", "unreachable".
std::string OutcomeName(Outcome outcome);

/// What the grasp must touch, and what it must not.
/// Obstacle voxels made ready for collision tests (an FCL octree over an OctoMap tree): built
/// once from a set of voxels and shared by the testers of every scene that has those voxels.
class VoxelObstacles;
/// Throws std::invalid_argument unless voxels_W is empty or has a finite resolution > 0 and finite
/// centres.
std::shared_ptr<const VoxelObstacles> BuildVoxelObstacles(const model::OccupiedVoxels& voxels_W);
/// False when no voxel's cube overlaps box_W, so nothing inside box_W can collide with the voxels
/// (the tester then skips FCL's octree query for a link whose bounds are box_W); true when one
/// may. Never false when a voxel overlaps the box. Eight lookups in a summed-volume table of the
/// voxels' cells.
bool MayOverlap(const VoxelObstacles& voxels, const Eigen::AlignedBox3d& box_W);

/// A triangle mesh made ready for the tester's collision tests (an FCL OBB tree): built once and
/// shared by the testers of every scene that has the mesh (in a cloud's plan, each object is one
/// target's object and every other target's obstacle, in its plan and in its cross-check).
class CollisionMesh;

/// Null for a mesh without triangles. With `distances`, also the tree the tester measures the
/// contacts' distances on (an OBBRSS tree; a scene's object needs it, its obstacles do not).
/// Throws std::invalid_argument for a triangle that indexes no vertex
/// (model::TriangleMesh::Validate).
std::shared_ptr<const CollisionMesh> BuildCollisionMesh(const model::TriangleMesh& mesh_W,
                                                        bool distances = false);

struct GraspScene {
  model::TriangleMesh object_W;             ///< The object's (true or reconstructed) mesh.
  std::string object_material = "plastic";  ///< For the friction table.
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();  ///< Torque reference point c.
  double torque_scale = 0.1;                     ///< ρ, m: largest distance from c to the surface.
  /// The direction against gravity (unit) when known, e.g. the support's normal: each grasp's
  /// QualityResult::lift is measured along it (TesterOptions::compute_lift).
  std::optional<Eigen::Vector3d> up_W;
  std::vector<model::TriangleMesh> obstacles_W;  ///< Never grasped; never to be passed through.
  /// Occupied cells (e.g. an OctoMap of a cloud's other objects and table, with the unknown space
  /// behind them), collided with like obstacles. Empty: none.
  model::OccupiedVoxels obstacle_voxels_W;
  /// Optional: BuildVoxelObstacles(obstacle_voxels_W), built already (e.g. once for a plan and its
  /// cross-check); the tester then does not build it again. Null: the tester builds it.
  std::shared_ptr<const VoxelObstacles> obstacle_voxels_built;
  /// Optional: BuildCollisionMesh(object_W), built already (with or without `distances`); null:
  /// the tester builds it.
  std::shared_ptr<const CollisionMesh> object_built;
  /// Optional: BuildCollisionMesh of each of obstacles_W, in order (null for a mesh without
  /// triangles); empty: the tester builds them. The tester checks each against its mesh's vertex
  /// and triangle counts.
  std::vector<std::shared_ptr<const CollisionMesh>> obstacles_built;
  /// When set, every pose of the palm must be reachable by this arm (see planning/reach.h).
  std::shared_ptr<const ReachChecker> arm;
};

struct GraspContact {
  std::string link;
  Contact contact;  ///< p_W on the object, nhat_W into the object, friction μ.
};

struct GraspResult {
  GraspCandidate candidate;
  Outcome outcome = Outcome::kNoContact;
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< The palm at the final grasp.
  hand::HandState closed;                                  ///< Joint values at the final grasp.
  Eigen::VectorXd dofs;                                    ///< DOF values at the final grasp.
  std::vector<GraspContact> contacts;
  QualityResult quality;
  int backoffs = 0;
  /// The arm's joint values (rad) holding the hand at X_WH; empty without an arm or when the
  /// outcome is not kEvaluated.
  Eigen::VectorXd arm_joints;
};

/// Obstacles of a scene to leave out (GraspTester::Test's second form).
struct ObstaclesLeftOut {
  std::vector<bool> meshes;  ///< Per obstacles_W entry: left out (entries past the end: kept).
  bool voxels = false;       ///< The obstacle voxels are left out.
};

/// What `smaller` leaves out of `scene` when it is `scene` with some of its obstacle meshes (the
/// rest in order) and possibly its voxels left out, everything else the same (object mesh,
/// material, centre, torque scale, arm); nullopt when it is not. Prebuilt trees are taken to be
/// their meshes' (the testers check their counts only).
std::optional<ObstaclesLeftOut> LeftOut(const GraspScene& scene, const GraspScene& smaller);

namespace internal {
struct Trace;
}

/// Collision geometry of a scene and a hand, built once and shared (read-only) by every thread.
/// FCL stays inside the .cc.
class GraspTester {
 public:
  GraspTester(const hand::HandModel& hand, GraspScene scene, TesterOptions options);
  ~GraspTester();
  GraspTester(const GraspTester&) = delete;
  GraspTester& operator=(const GraspTester&) = delete;

  /// Runs one candidate. Thread-safe: concurrent calls share only read-only geometry.
  GraspResult Test(const GraspCandidate& candidate) const;
  /// Test(candidate), telling too whether Test in this scene without the obstacles `left_out`
  /// gives this very result: *same_without is true when none of the run's collision answers
  /// rested on them (each link query is asked of the object and the kept obstacles first; only one
  /// that none of those but a left-out obstacle answers "collides" rests on it). Then every query
  /// of the run has the same answer in the smaller scene, so its run takes the same steps to the
  /// same result. False does not mean the result differs there.
  GraspResult Test(const GraspCandidate& candidate, const ObstaclesLeftOut& left_out,
                   bool* same_without) const;

  /// The hand's joint values at the start of `candidate`: its preshape, or for a parallel jaw
  /// with `candidate.opening` > 0 the DOFs at which the fingertips are that far apart along x_H
  /// (interpolated between the DOFs' limits, where the distance is linear in them; clamped to the
  /// limits). Throws std::invalid_argument for an unknown preshape.
  hand::HandState OpenState(const GraspCandidate& candidate) const;
  /// The hand's largest extent along +z_H in `preshape` (open), m: how far in front of the palm the
  /// open hand reaches, so a start pose that far (plus a margin) from the surface is clear of it.
  double PreshapeReach(const std::string& preshape) const;
  /// The palm's (root link's) largest distance from the approach axis z_H, m.
  double PalmRadius() const;

  const hand::HandModel& hand() const { return hand_; }
  const GraspScene& scene() const { return scene_; }

 private:
  GraspResult Run(const GraspCandidate& candidate, internal::Trace* trace) const;
  struct Impl;
  const hand::HandModel& hand_;
  GraspScene scene_;
  TesterOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace planning
