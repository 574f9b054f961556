#pragma once
/// @file
/// Signed distance from a point to a primitive's surface: negative inside the solid, zero on the
/// surface, positive outside (metres). Used to assign points to primitives and to measure meshes
/// against known shapes.

#include <Eigen/Core>

#include "model/primitive.h"
#include "model/shapes.h"

namespace model {

/// Signed distance from p_PQ (in the shape's frame P) to the surface of `shape`. Exact (the
/// Euclidean distance to the nearest surface point, with sign) for all four shapes, including the
/// cone's base rim and apex.
double SignedDistance(const Shape& shape, const Eigen::Vector3d& p_PQ);

/// The same for a posed primitive and a point p_WQ in its scene frame W.
double SignedDistance(const Primitive& primitive, const Eigen::Vector3d& p_WQ);

}  // namespace model
