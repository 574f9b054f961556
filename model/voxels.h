#pragma once
/// @file
/// Occupied space as a value: the cells of an occupancy map (e.g. an OctoMap built from a cloud)
/// that the planner must treat as obstacles. perception/ makes it, planning/ collides against it;
/// neither sees the other's library types.

#include <Eigen/Core>
#include <vector>

namespace model {

/// Axis-aligned cubes of edge `resolution` (m) centred at `centers_W`, all in one frame W.
/// The centres lie on the grid of the map that made them (an OctoMap's leaf centres), so
/// re-inserting them into a map of the same resolution recovers the same cells. No centre is
/// repeated.
struct OccupiedVoxels {
  double resolution = 0.005;
  std::vector<Eigen::Vector3d> centers_W;

  bool empty() const { return centers_W.empty(); }
  size_t size() const { return centers_W.size(); }
};

}  // namespace model
