#pragma once
/// @file
/// A named primitive placed in a scene: its shape (in its own frame P) and its pose X_WP in the
/// scene's frame W. Fitted primitives also carry their fit statistics.

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "model/shapes.h"

namespace model {

struct Primitive {
  std::string name;
  Shape shape;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  std::optional<int> inliers;  ///< Points that support a fitted primitive.
  std::optional<double> rms;   ///< RMS point-to-surface distance of the fit, m.
};

}  // namespace model
