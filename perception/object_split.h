#pragma once
/// @file
/// Objects that touch: one cluster whose primitives stand on the support side by side is split
/// into one object per standing primitive, of the points nearest it, to be fitted again.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "perception/fit_primitives.h"
#include "perception/point_cloud.h"

namespace perception {

/// Settings of SplitTouching. Lengths in metres.
struct SplitOptions {
  /// A primitive after the first stands on the support on its own when its inliers reach this
  /// close to the cluster's lowest point (FitOptions::distance_threshold: the rule by which
  /// FitPrimitives lets a part stand), or it is a sphere whose bottom is this close to the
  /// support (a ball's foot is hidden under it) ...
  double stand_distance = 0.005;
  /// ... it has at least this many inliers (ClusterOptions::min_size: an object's worth) ...
  int min_points = 100;
  /// ... its top is at least this high above the support (SceneFitOptions::min_object_height) ...
  double min_height = 0.015;
  /// ... it is no thinner than this (a box's side, a cylinder's diameter: a face of a box the
  /// fit took apart is a sheet a millimetre thick) ...
  double min_thickness = 0.01;
  /// ... and its inliers lie within this RMS distance of it (a good fit: an object's primitive
  /// at 0.5-1.5 mm; a stand-in across the gaps of a cluster the fit could not explain at 2.4).
  double max_rms = 0.002;
};

/// One object of a split cluster.
struct SplitObject {
  /// Indices into the cluster of its points, ascending.
  std::vector<int> indices;
  /// Where it came from, for people; empty when the cluster is not split.
  std::string message;
};

/// Splits `cluster` (the points FitPrimitives fitted `fit` to) into objects: the first primitive
/// and every later one that stands on the support on its own (SplitOptions; a box aligned with a
/// box body, axes within 10 degrees, does not: one box cut in two) each make an object, and every
/// point goes to the one of those primitives nearest it (unsigned distance). The objects are to be
/// fitted again on their points: a part (a handle, a neck) goes with the body its points hang
/// from. Without a support, or with one standing primitive, the cluster is one object of all its
/// points. Deterministic; objects in the order of their primitive.
std::vector<SplitObject> SplitTouching(const PointCloud& cluster, const FitResult& fit,
                                       const std::optional<Eigen::Vector4d>& support_plane,
                                       const SplitOptions& options = {});

}  // namespace perception
