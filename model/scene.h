#pragma once
/// @file
/// A scene of objects made of shape primitives, and its YAML file format
/// (docs/model_format.md). One format serves hand-made object models
/// (data/models/*.yaml), scenes fitted to point clouds
/// (`primgrasp fit`, frame "sensor") and worlds with obstacles.
///
/// Every pose and position is expressed in the scene frame W named by
/// Scene::frame, in metres (a file may say `units: mm`; the loader converts,
/// the writer always writes metres). A mesh file holds the object's true
/// geometry in the same frame W, in metres.

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "model/mesh.h"
#include "model/primitive.h"

namespace model {

/// An object (to be grasped) or an obstacle (never grasped: a table, a shelf).
struct SceneObject {
  /// Unique among the scene's objects and obstacles.
  std::string name;
  /// Material for the friction lookup ("glass", "plastic", ...); checked by the
  /// planner.
  std::string material = "plastic";
  /// Absolute path of the true geometry (PLY, metres, frame W), or empty.
  std::string mesh_path;
  /// Centre of mass in W when known; otherwise use VolumeCentroid().
  std::optional<Eigen::Vector3d> center_of_mass_W;
  /// The simplified model the grasp planner works on. Objects have at least
  /// one; an obstacle has primitives, a mesh, or both.
  std::vector<Primitive> primitives;
  /// Objects only: the name of the other object or obstacle it stands on (a can
  /// on a box), or empty for the support (the table) or not known. The
  /// planner's support rules then take that one's top as the support.
  std::string rests_on;
};

/// A robot arm that carries the hand (worlds for reachability, docs/model_format.md).
struct ArmMount {
  /// The arm's data folder name, e.g. "puma560" (data/arms/<model>).
  std::string model;
  /// The arm's base frame B in the scene frame W.
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  /// The hand's palm frame H in the arm's flange frame F (the tool transform).
  Eigen::Isometry3d X_FH = Eigen::Isometry3d::Identity();
};

struct Scene {
  /// Name of the frame W that every pose is expressed in ("world", or "sensor"
  /// for fitted clouds).
  std::string frame = "world";
  std::vector<SceneObject> objects;
  std::vector<SceneObject> obstacles;
  /// The arm the hand is mounted on, if the scene is a world with one.
  std::optional<ArmMount> arm;
  /// The file the scene was loaded from (empty if built in code); used in
  /// messages only.
  std::string source_path;
};

/// Reads a scene file. Relative `mesh:` paths are resolved against the file's
/// folder and stored absolute. Throws std::runtime_error naming the file, the
/// line (1-based) and the field, e.g. "mug.yaml:14:
/// objects[0].primitives[1].radius: must be finite and > 0; got -0.02", for a
/// missing or unreadable file, garbled YAML, an unknown or duplicate field, a
/// missing required field, a non-numeric value, a list of the wrong length, a
/// non-finite or non-positive size, a quaternion whose norm is off by more than
/// 1e-3 (smaller errors are normalised), a mesh file that does not exist, and a
/// name used twice.
Scene LoadScene(const std::string& path);

/// The largest scene file LoadScene reads (a hand-made model is a few kilobytes; yaml-cpp bounds
/// the nesting depth itself).
inline constexpr std::uintmax_t kMaxSceneFileBytes = std::uintmax_t{16} << 20;

/// The scene as YAML text (units: m; numbers printed in the shortest form that
/// reads back exactly, so LoadScene(WriteScene(s)) reproduces s). Absolute mesh
/// paths are written relative to `mesh_base_dir` when it is not empty. Throws
/// std::invalid_argument, naming the object and field, if the scene would not
/// load back: an empty or repeated name, an object without primitives, an
/// obstacle with neither primitives nor mesh, a non-finite pose, a pose whose
/// rotation is not orthonormal, negative fit statistics.
std::string SceneToYaml(const Scene& scene, const std::string& mesh_base_dir = "");

/// Writes SceneToYaml(scene, folder of `path`) to `path` atomically (see
/// atomic_file.h): on any error nothing is written and the old file, if any, is
/// left as it was.
void WriteScene(const Scene& scene, const std::string& path);

/// The volume-weighted centroid of the object's primitives in W (overlapping
/// primitives count their common volume twice). Throws std::invalid_argument if
/// the object has no primitives.
Eigen::Vector3d VolumeCentroid(const SceneObject& object);

/// The union of the object's primitives, tessellated (`segments` around curved surfaces) and posed
/// in W; overlapping primitives overlap in the mesh. Empty for an object without primitives.
TriangleMesh PrimitivesMesh(const SceneObject& object, int segments = 48);

/// center_of_mass_W when given, otherwise VolumeCentroid(object).
Eigen::Vector3d CenterOfMass(const SceneObject& object);

/// The object (not obstacle) called `name`, or nullptr.
const SceneObject* FindObject(const Scene& scene, const std::string& name);

/// A one-line-per-primitive description with enough digits to paste into a
/// test.
std::string ToString(const SceneObject& object);

}  // namespace model
