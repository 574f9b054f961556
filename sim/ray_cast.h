#pragma once
/// @file
/// Exact intersection of a ray with a solid shape primitive (model/shapes.h), in the primitive's
/// own frame P: sphere, finite capped cylinder, finite cone with its base disc, box; and with the
/// union of posed primitives (a single view of them: occlusion by the nearest hit).

#include <Eigen/Core>
#include <vector>

#include "model/primitive.h"
#include "model/shapes.h"

namespace sim {

/// The smallest t > 0 such that origin_P + t · direction_P lies on the surface of `shape` (the
/// closed solid's boundary: caps and base disc included), or +infinity when the ray misses.
/// `direction_P` need not be unit: t is in units of its length (the renderer passes directions
/// with z_C = 1, so t is the depth). A ray that only grazes an edge or a tangent point counts as a
/// hit; a ray that starts inside the solid returns its exit point. A zero or non-finite direction
/// returns +infinity.
double IntersectRay(const model::Shape& shape, const Eigen::Vector3d& origin_P,
                    const Eigen::Vector3d& direction_P);

/// The nearest hit of the ray origin_F + t · direction_F with the union of `primitives_F` (each
/// posed by its X_WP in a frame F): the smallest IntersectRay over them, each in its own frame
/// (origin X_PF · origin_F, direction R_PF · direction_F), +infinity when the ray misses them
/// all. `hit`, if not null, gets the index of the primitive hit, the first listed at ties, or -1.
double IntersectRay(const std::vector<model::Primitive>& primitives_F,
                    const Eigen::Vector3d& origin_F, const Eigen::Vector3d& direction_F,
                    int* hit = nullptr);

}  // namespace sim
