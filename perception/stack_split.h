#pragma once
/// @file
/// Objects that stand on other objects: one cluster with a level top face that something stands
/// on is split into the object below and the objects on its face, each with the plane it stands
/// on, to be fitted on its own.
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "perception/point_cloud.h"

namespace perception {

/// Settings of SplitStacked. Lengths in metres, angles in radians.
struct StackOptions {
  /// A point faces up when its normal is within this of the support's normal ...
  double face_angle = 15.0 * M_PI / 180.0;
  /// ... and a top face is a level where at least min_face_points such points lie within
  /// face_distance of one height (FitOptions::distance_threshold; the densest such height), ...
  double face_distance = 0.005;
  int min_face_points = 50;
  /// ... at least min_height above the support (SceneFitOptions::min_object_height: the object
  /// below is an object).
  double min_height = 0.015;
  /// More than 2 face_distance above a face, the points closer than this to one another make
  /// one candidate (a gap of a centimetre parts two objects side by side on one box) ...
  double tolerance = 0.01;
  /// ... which stands on the face when it has at least min_points points (ClusterOptions::
  /// min_size), its top is min_height above the face, at least min_feet_inside of its feet (its
  /// points 2-4 face_distance above the face) lie over the face's convex hull grown by margin,
  /// and none of its feet beyond that is connected (points closer than `tolerance`) to points
  /// lower than face_distance under the face beyond it. The feet of a neighbour beside the object
  /// below stand outside the face and its side reaches down; those of an object on a box stand
  /// inside, or at the hull's edge where the object hides the face behind it. Its foot (the points
  /// within 2 face_distance of the face inside its own outline grown by 3 mm, but those facing
  /// up) and the stray points above the face within 3 cm of it go with it.
  int min_points = 100;
  double margin = 0.01;
  double min_feet_inside = 0.3;
  /// At most this many faces are taken apart one on another (a can on a box on a box needs two;
  /// faces side by side count once).
  int max_levels = 3;
  /// False (with the field and the bad value in `error`, if not null) unless every length is
  /// finite and > 0, face_angle in (0, pi/2), min_feet_inside in (0, 1] and the counts >= 1.
  bool IsValid(std::string* error = nullptr) const;
};

/// One object of a split cluster.
struct StackPart {
  /// Indices into the cluster of its points, ascending.
  std::vector<int> indices;
  /// The plane it stands on, (nhat, d) with nhat · p + d = 0 and the object on the positive
  /// side: the support, or the top face it stands on (the support's normal, at the face's height).
  Eigen::Vector4d support = Eigen::Vector4d::Zero();
  /// The part whose top face it stands on (an index into SplitStacked's result), -1 for the
  /// support.
  int resting_on = -1;
  /// For resting_on >= 0: the points of that face (indices into the cluster).
  std::vector<int> face;
  /// Where it came from, for people; empty for a part standing on the support.
  std::string message;
};

/// Splits `cluster` (points with normals facing the sensor, above `support`, (nhat, d) with
/// nhat · p + d = 0) into the objects below and on its top faces (StackOptions). Each face is
/// tried from the lowest up; what stands on none stays with the object below, and each part is
/// searched again for faces of its own, to max_levels. Without such a face, or without normals,
/// the result is one part of all the points. Deterministic: parts below first, then those on the
/// face in the order of their pieces' first points. Throws std::invalid_argument for invalid
/// options, a support that is not finite with a unit normal, or normals that are not one per point.
std::vector<StackPart> SplitStacked(const PointCloud& cluster, const Eigen::Vector4d& support,
                                    const StackOptions& options = {});

}  // namespace perception
