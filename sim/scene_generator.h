#pragma once
/// @file
/// Random scenes with known shapes (docs/sim.md): graspable objects made of primitives, clutter
/// that is not graspable, a sensor (a depth camera or a scanning laser), the rendered cloud and
/// the ground truth. The scene kind (SceneKinds()) says which: by default ("tabletop") 1–4
/// objects resting apart on a table seen by a depth camera from the front.
///
/// Frames: T, the table frame (z up, the table top is the plane z = 0, the table centred on the
/// origin in x and y, the camera on the −x side; for "no_table" the object's own resting frame);
/// C, the camera's optical frame (x right, y down, z forward); S, the sensor frame the cloud is
/// recorded in (C for the camera kinds, the scanner's own frame for "laser"); F, the frame the
/// cloud and truth are expressed in: S, except for "world_frame" where it is a z-up world W.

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

/// The scene kinds, in this order: "tabletop" (the default), "near_far", "world_frame",
/// "no_table", "floor", "touching", "stacked", "laser", "wide" (docs/sim.md has a table).
const std::vector<std::string>& SceneKinds();

/// The materials of the grasp planner's friction table (planning/friction.h KnownMaterials()
/// without "frictionless"; tests check that they match), which wide_sizes draws from: "glass",
/// "metal", "plastic", "rubber", "stone", "wood".
const std::vector<std::string>& FrictionMaterials();

/// Settings of GenerateScene. Lengths in metres, angles in radians.
struct GeneratorOptions {
  /// One of SceneKinds(). A kind may fix some of the fields below (docs/sim.md): "near_far",
  /// "floor" and "laser" their own camera ranges, "wide" wide_sizes = true and min_gap <= 5 mm;
  /// "touching" draws at least 2 objects, "stacked" 2 plus min..max − 2 more, "no_table" 1.
  std::string scene = "tabletop";
  /// Wider object draws (docs/sim.md): sizes the hand can and cannot enclose, cones of 8–60 deg
  /// half angle, flasks steep to shallow, materials drawn from FrictionMaterials(). Off by
  /// default (the draws of every kind are then the table's in docs/sim.md).
  bool wide_sizes = false;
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

  /// False (with the field and the bad value in `error`, if not null) unless scene is one of
  /// SceneKinds(), 0 <= min_objects
  /// <= max_objects <= 6, kinds non-empty and each known, 0.3 <= min_distance <= max_distance
  /// <= 3, 10 deg <= min_elevation <= max_elevation <= 85 deg, 0 <= min_gap <= 0.1,
  /// min_visible_pixels >= 1, max_attempts >= 1, and valid intrinsics and noise.
  bool IsValid(std::string* error) const;
};

/// The scan pattern of a "laser" scene (all zero otherwise): a regular grid of `columns` rays
/// `azimuth_step` apart (rad) by `rows` rays `elevation_step` apart about the look direction.
struct ScanGrid {
  double azimuth_step = 0;
  double elevation_step = 0;
  int columns = 0;
  int rows = 0;
  /// The range noise's standard deviation (m); 0 without noise.
  double range_sigma = 0;
};

/// A generated scene and how it was made.
struct GeneratedScene {
  /// The scene kind (SceneKinds()).
  std::string scene;
  /// The ground truth in the cloud's own frame F: frame "sensor" (F = S: the camera's optical
  /// frame, or the scanner's frame for "laser"), or "world" for "world_frame" (F = W). The
  /// objects (graspable; their primitives posed in F; no mesh) and the obstacles ("table", with
  /// clutter "large_box" and/or "flat_item", and for "floor" also "floor" and "floor_box_<i>").
  model::Scene truth_C;
  /// The rendered cloud in F (with noise unless options.noise.enabled is false); its labels index
  /// truth_C's objects, then obstacles. Organized 640x480 for the camera kinds, unorganized
  /// (height 1, returns only) for "laser". cloud.viewpoint is X_FS for "world_frame" with an even
  /// seed, identity otherwise.
  OrganizedCloud cloud;
  /// The sensor frame S's pose in the table frame T.
  Eigen::Isometry3d X_TC = Eigen::Isometry3d::Identity();
  /// The sensor frame S's pose in F (identity unless "world_frame").
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();
  /// The laser's scan pattern ("laser" only).
  ScanGrid scan;
  /// The kind of each object (ObjectKinds() names), in truth_C.objects order.
  std::vector<std::string> kinds;
  /// What each object rests on: "table", the name of the object under it ("stacked": the upper
  /// object stands on the lower box's top face), or "" ("no_table").
  std::vector<std::string> resting_on;
  /// Pixels of each object in the noise-free image (truth_C.objects order).
  std::vector<int> visible_pixels;
  /// Scenes drawn until one passed (1 = the first).
  int attempts = 0;
  /// One line for people: the seed, the scene kind, the objects, the clutter, the sensor.
  std::string message;
};

/// Draws a scene of kind options.scene from `seed` (sim::Random; the same seed and options give
/// the same scene and cloud bit for bit). Objects rest on the table top (their lowest point at
/// z = 0 in T), are rotated uniformly about the vertical, keep min_gap between footprints, and lie
/// inside the image (their bounding boxes project inside it) with at least min_visible_pixels
/// visible (a fifth of it in laser returns); the kinds differ as docs/sim.md says.
/// Throws std::invalid_argument for invalid options and std::runtime_error (naming the seed) when
/// max_attempts scenes all fail.
GeneratedScene GenerateScene(const GeneratorOptions& options, uint64_t seed);

}  // namespace sim
