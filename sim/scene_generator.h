#pragma once
/// @file
/// Random tabletop scenes with known shapes (docs/sim.md): 1–4 graspable objects made of
/// primitives resting on a table, clutter that is not graspable, a depth camera looking at the
/// table, the rendered cloud and the ground truth.
///
/// Frames: T, the table frame (z up, the table top is the plane z = 0, the table centred on the
/// origin in x and y, the camera on the −x side); C, the camera's optical frame (x right, y down,
/// z forward). The cloud and the truth are in C; X_TC says where the camera was.

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "model/scene.h"
#include "sim/render_depth.h"

namespace sim {

/// The object kinds the generator knows, in this order: "sphere", "cylinder" (upright),
/// "lying_cylinder", "cone" (on its base), "lying_cone" (on its side), "box" (on any face),
/// "mug" (cylinder body + box handle), "flask" (cone body + cylinder neck).
const std::vector<std::string>& ObjectKinds();

/// Settings of GenerateScene. Lengths in metres, angles in radians.
struct GeneratorOptions {
  /// The number of objects is drawn uniformly from [min_objects, max_objects].
  int min_objects = 1;
  int max_objects = 4;
  /// The kinds to draw from (uniformly), each one of ObjectKinds(); repeats weight a kind.
  std::vector<std::string> kinds = ObjectKinds();
  /// Camera distance from its look-at point on the table top, and elevation of the camera above
  /// the table plane seen from that point (the optical axis's angle below horizontal).
  double min_distance = 0.6;
  double max_distance = 1.1;
  double min_elevation = 30.0 * M_PI / 180.0;
  double max_elevation = 70.0 * M_PI / 180.0;
  /// A large box at the table's back edge and a thin flat item on the table, both obstacles.
  bool clutter = true;
  /// Smallest gap between the footprints (projections on the table) of any two of the objects and
  /// clutter items.
  double min_gap = 0.02;
  /// Every object must have at least this many pixels in the noise-free image, after occlusion.
  int min_visible_pixels = 150;
  /// Scenes drawn before giving up (each failing placement or visibility check draws again).
  int max_attempts = 200;
  CameraIntrinsics intrinsics;
  DepthNoise noise;

  /// False (with the field and the bad value in `error`, if not null) unless 0 <= min_objects
  /// <= max_objects <= 6, kinds non-empty and each known, 0.3 <= min_distance <= max_distance
  /// <= 3, 10 deg <= min_elevation <= max_elevation <= 85 deg, 0 <= min_gap <= 0.1,
  /// min_visible_pixels >= 1, max_attempts >= 1, and valid intrinsics and noise.
  bool IsValid(std::string* error) const;
};

/// A generated scene and how it was made.
struct GeneratedScene {
  /// The ground truth in C (frame "sensor"): the objects (graspable; their primitives posed in C;
  /// no mesh) and the obstacles ("table", and with clutter "large_box" and/or "flat_item").
  model::Scene truth_C;
  /// The rendered cloud in C (with noise unless options.noise.enabled is false); its labels index
  /// truth_C's objects, then obstacles.
  OrganizedCloud cloud;
  /// The camera's pose in the table frame T.
  Eigen::Isometry3d X_TC = Eigen::Isometry3d::Identity();
  /// The kind of each object (ObjectKinds() names), in truth_C.objects order.
  std::vector<std::string> kinds;
  /// Pixels of each object in the noise-free image (truth_C.objects order).
  std::vector<int> visible_pixels;
  /// Scenes drawn until one passed (1 = the first).
  int attempts = 0;
  /// One line for people: the seed, the objects, the clutter, the camera.
  std::string message;
};

/// Draws a scene from `seed` (sim::Random; the same seed and options give the same scene and
/// cloud bit for bit). Objects rest on the table top (their lowest point at z = 0 in T), are
/// rotated uniformly about the vertical, keep min_gap between footprints, and lie inside the
/// image (their bounding boxes project inside it) with at least min_visible_pixels visible.
/// Throws std::invalid_argument for invalid options and std::runtime_error (naming the seed) when
/// max_attempts scenes all fail.
GeneratedScene GenerateScene(const GeneratorOptions& options, uint64_t seed);

}  // namespace sim
