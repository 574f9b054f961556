#pragma once
/// @file
/// Objects that touch, by the creases between them: one cluster whose surface falls into convex
/// pieces (PCL's supervoxels and LCCP, locally convex connected patches) of which several stand on
/// the support side by side is split into one object per standing piece, before the fit. The
/// crease where two objects meet is concave; the faces of one box, the side and top of a can meet
/// at convex edges.
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "perception/point_cloud.h"

namespace perception {

/// Settings of SplitConvex. Lengths in metres, angles in radians.
struct ConvexSplitOptions {
  /// Supervoxels: the voxel size and the spacing of their seeds.
  double voxel = 0.005;
  double seed = 0.02;
  /// Two adjacent supervoxels join when they meet at a convex edge, or at a concave one whose
  /// normals differ by less than this (noise on a flat face).
  double concavity_tolerance = 10.0 * M_PI / 180.0;
  /// LCCP's extended convexity: an edge is convex only when the edges around it are too (it
  /// parts objects whose crease noise blurs, and cuts single objects more often).
  bool extended_convexity = false;
  /// A piece stands on the support when its lowest point is within stand_distance of the
  /// cluster's lowest point, it has at least min_points points (ClusterOptions::min_size) and its
  /// top is min_height above the support (SceneFitOptions::min_object_height), and its outline on
  /// the support does not lie inside a larger standing piece's (a mug's inner wall inside its
  /// outer one).
  double stand_distance = 0.01;
  int min_points = 100;
  double min_height = 0.015;
  /// False (with the field and the bad value in `error`, if not null) unless every length is
  /// finite and > 0, concavity_tolerance in (0, pi/2) and min_points >= 1.
  bool IsValid(std::string* error = nullptr) const;
};

/// One object of a split cluster.
struct ConvexPart {
  /// Indices into the cluster of its points, ascending.
  std::vector<int> indices;
  /// Where it came from, for people.
  std::string message;
};

/// Splits `cluster` (points with normals, above `support`, (nhat, d) with nhat · p + d = 0) into
/// one part per convex piece that stands on the support (ConvexSplitOptions); every other point
/// goes to the standing piece nearest it (a handle with the mug it hangs from). With fewer than
/// two standing pieces, or without normals, the result is empty: the cluster is one object.
/// Deterministic; parts in the order of their first point. Throws std::invalid_argument for
/// invalid options or a support that is not finite with a unit normal.
std::vector<ConvexPart> SplitConvex(const PointCloud& cluster, const Eigen::Vector4d& support,
                                    const ConvexSplitOptions& options = {});

}  // namespace perception
