#pragma once
/// @file
/// A set of occupied cubes of one size, by their centres: how an obstacle map reaches the planner
/// without any octree type.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace model {

/// Axis-aligned cubes of edge `resolution` (metres) centred at centers_W, in the frame W named
/// by whoever made them (the sensor frame for maps built from clouds). No centre is repeated.
struct OccupiedVoxels {
  double resolution = 0.0;
  std::vector<Eigen::Vector3d> centers_W;

  size_t size() const { return centers_W.size(); }
  bool empty() const { return centers_W.empty(); }
};

}  // namespace model
