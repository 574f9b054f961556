#pragma once
/// @file
/// A shape primitive placed in a scene: the shape (in its own frame P, see
/// shapes.h) and its pose X_WP in the scene's frame W (metres). Fitted
/// primitives also carry the statistics of the fit.

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "model/shapes.h"

namespace model {

struct Primitive {
  /// Unique within its object, e.g. "body", "handle".
  std::string name;
  Shape shape;
  /// Pose of the primitive's frame P (centre, axis +z) in the scene frame W.
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  /// Number of cloud points the primitive was fitted to (fitted scenes only).
  std::optional<int> inliers;
  /// Root-mean-square distance of those points to the surface, in metres
  /// (fitted scenes only).
  std::optional<double> rms;
};

/// Volume of the primitive's shape in m^3.
double Volume(const Primitive& primitive);

/// Centroid of the primitive's solid, expressed in W.
Eigen::Vector3d Centroid_W(const Primitive& primitive);

/// "body: Cylinder(radius=0.04, height=0.1) at p=[...] q=[...]" (plus fit
/// statistics if any).
std::string ToString(const Primitive& primitive);

}  // namespace model
