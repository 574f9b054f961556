#include "perception/stack_split.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include "perception/clusters.h"
#include "perception/planar_hull.h"

namespace perception {
namespace {

// How far outside its outline a point of an object's foot may be (noise on its sides).
constexpr double kFootMargin = 0.003;
// How far from an object on a face a stray point above the face may be to go with it.
constexpr double kStrayDistance = 0.03;

std::string Bad(const std::string& field, double value, const std::string& rule) {
  return "StackOptions: " + field + " must be " + rule + "; got " + std::to_string(value);
}

std::string Millimetres(double metres) {
  return std::to_string(static_cast<int>(std::lround(metres * 1e3))) + " mm";
}

class Splitter {
 public:
  Splitter(const PointCloud& cluster, const Eigen::Vector4d& support, const StackOptions& options)
      : cluster_(cluster), support_(support), options_(options) {}

  // The parts of `subset` (indices into the cluster) standing on `plane`, their resting_on
  // relative to the result.
  std::vector<StackPart> Split(std::vector<int> subset, const Eigen::Vector4d& plane,
                               int level) const {
    std::vector<StackPart> out;
    if (level < options_.max_levels && cluster_.has_normals()) {
      if (SplitAtAFace(subset, plane, level, &out)) return out;
    }
    StackPart whole;
    whole.indices = std::move(subset);
    whole.support = plane;
    out.push_back(std::move(whole));
    return out;
  }

 private:
  // The levels of up-facing points, lowest first: where at least min_face_points such points
  // lie within face_distance of one, each the median of those around the densest spot of its run.
  std::vector<double> Levels(const std::vector<int>& subset, const Eigen::Vector4d& plane) const {
    const Eigen::Vector3f up = plane.head<3>().cast<float>();
    const float cos_face = static_cast<float>(std::cos(options_.face_angle));
    std::vector<double> heights;
    for (int i : subset) {
      if (!(cluster_.normals[i].dot(up) >= cos_face)) continue;  // a NaN normal faces nowhere
      const double h = Height(plane, cluster_.points[i]);
      if (h >= options_.min_height) heights.push_back(h);
    }
    std::sort(heights.begin(), heights.end());
    const size_t n = heights.size();
    const double fd = options_.face_distance;
    // Points within fd of each one (two pointers over the sorted heights).
    std::vector<size_t> density(n);
    for (size_t i = 0, lo = 0, hi = 0; i < n; ++i) {
      while (heights[lo] < heights[i] - fd) ++lo;
      while (hi < n && heights[hi] <= heights[i] + fd) ++hi;
      density[i] = hi - lo;
    }
    std::vector<double> levels;
    const size_t need = static_cast<size_t>(options_.min_face_points);
    for (size_t i = 0; i < n;) {
      if (density[i] < need) {
        ++i;
        continue;
      }
      // The densest point within 4 fd above the first dense one.
      size_t best = i;
      for (size_t j = i; j < n && heights[j] <= heights[i] + 4 * fd; ++j)
        if (density[j] > density[best]) best = j;
      // The level: the median of the points within fd of it (the densest point of a flat face
      // is any of them, its lowest first).
      const auto lo = std::lower_bound(heights.begin(), heights.end(), heights[best] - fd);
      const auto hi = std::upper_bound(heights.begin(), heights.end(), heights[best] + fd);
      const double level = *(lo + (hi - lo) / 2);
      levels.push_back(level);
      while (i < n && heights[i] <= level + 2 * fd) ++i;
    }
    return levels;
  }

  // Whether a point of `from` is connected to one of `to`, through points of `via`, by points
  // closer than options_.tolerance to one another (EuclideanClusters over the three together).
  bool ReachesDown(const std::vector<int>& from, const std::vector<int>& via,
                   const std::vector<int>& to) const {
    if (from.empty() || to.empty()) return false;
    std::vector<Eigen::Vector3f> points;
    for (const auto* list : {&from, &via, &to})
      for (int i : *list) points.push_back(cluster_.points[i]);
    const size_t n = from.size(), m = from.size() + via.size();
    for (const std::vector<int>& c : EuclideanClusters(points, options_.tolerance)) {
      // Indices ascend: a component of a point of `from` and one of `to` starts and ends so.
      if (static_cast<size_t>(c.front()) < n && static_cast<size_t>(c.back()) >= m) return true;
    }
    return false;
  }

  // For each of `queries`, the group (of `groups`) of the point nearest it within `radius`, or
  // -1; ties to the lower group. The groups' points are bucketed in cells `radius` wide.
  std::vector<int> NearestGroup(const std::vector<std::vector<int>>& groups,
                                const std::vector<int>& queries, double radius) const {
    using Cell = std::array<int64_t, 3>;
    const auto cell = [&](const Eigen::Vector3f& p) {
      return Cell{static_cast<int64_t>(std::floor(p.x() / radius)),
                  static_cast<int64_t>(std::floor(p.y() / radius)),
                  static_cast<int64_t>(std::floor(p.z() / radius))};
    };
    std::map<Cell, std::vector<std::pair<int, int>>> grid;  // cell -> (group, point)
    for (size_t g = 0; g < groups.size(); ++g)
      for (int i : groups[g]) grid[cell(cluster_.points[i])].emplace_back(static_cast<int>(g), i);
    std::vector<int> out(queries.size(), -1);
    for (size_t k = 0; k < queries.size(); ++k) {
      const Eigen::Vector3f& q = cluster_.points[queries[k]];
      const Cell c = cell(q);
      double best = radius;
      for (int64_t dx = -1; dx <= 1; ++dx)
        for (int64_t dy = -1; dy <= 1; ++dy)
          for (int64_t dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find(Cell{c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (const auto& [g, i] : it->second) {
              const double d = (cluster_.points[i] - q).norm();
              if (d < best || (d == best && out[k] >= 0 && g < out[k])) {
                best = d;
                out[k] = g;
              }
            }
          }
    }
    return out;
  }

  bool SplitAtAFace(const std::vector<int>& subset, const Eigen::Vector4d& plane, int level,
                    std::vector<StackPart>* out) const {
    const Eigen::Vector3d n = plane.head<3>();
    const PlaneCoordinates across(n);
    auto in_plane = [&](int i) { return across(cluster_.points[i]); };
    const Eigen::Vector3f up = n.cast<float>();
    const float cos_face = static_cast<float>(std::cos(options_.face_angle));
    const double fd = options_.face_distance;
    for (const double top : Levels(subset, plane)) {
      std::vector<int> face, above;
      std::vector<Eigen::Vector2d> projected;
      for (int i : subset) {
        const double h = Height(plane, cluster_.points[i]);
        if (h > top + 2 * fd) {
          above.push_back(i);
        } else if (std::abs(h - top) <= fd && cluster_.normals[i].dot(up) >= cos_face) {
          face.push_back(i);
          projected.push_back(in_plane(i));
        }
      }
      if (static_cast<int>(above.size()) < options_.min_points) continue;
      const std::vector<Eigen::Vector2d> hull = ConvexHull2(std::move(projected));
      if (hull.size() < 3) continue;
      // Beyond the face, up to the feet: the points of a neighbour beside the object below (its
      // part above the face must not pass for an object on it), with those at the face's height
      // between, by which its upper part reaches down.
      std::vector<int> band, beside;
      for (int i : subset) {
        const double h = Height(plane, cluster_.points[i]);
        if (h > top + 2 * fd || InsideHull(hull, in_plane(i), -options_.margin)) continue;
        (h < top - fd ? beside : band).push_back(i);
      }
      std::vector<Eigen::Vector3f> points;
      points.reserve(above.size());
      for (int i : above) points.push_back(cluster_.points[i]);
      std::vector<std::vector<int>> standing;  // indices into the cluster
      std::vector<int> strays;                 // in components too small to be objects
      for (const std::vector<int>& component : EuclideanClusters(points, options_.tolerance)) {
        if (static_cast<int>(component.size()) < options_.min_points) {
          for (int k : component) strays.push_back(above[k]);
          continue;
        }
        double highest = -1;
        int feet = 0;
        std::vector<int> outside;  // feet beyond the face
        for (int k : component) {
          const int i = above[k];
          const double h = Height(plane, cluster_.points[i]);
          highest = std::max(highest, h);
          if (h > top + 4 * fd) continue;
          ++feet;
          if (!InsideHull(hull, in_plane(i), -options_.margin)) outside.push_back(i);
        }
        const int inside = feet - static_cast<int>(outside.size());
        if (highest - top < options_.min_height || feet == 0 ||
            inside < options_.min_feet_inside * feet || ReachesDown(outside, band, beside)) {
          continue;
        }
        std::vector<int> indices;
        for (int k : component) indices.push_back(above[k]);
        standing.push_back(std::move(indices));
      }
      if (standing.empty()) continue;
      // A stray point above the face (a mixed pixel at an object's edge) goes with the object on
      // the face nearest it, when that is within kStrayDistance: left below, it would raise the
      // lower object's top to its height.
      const std::vector<int> joins = NearestGroup(standing, strays, kStrayDistance);
      for (size_t k = 0; k < strays.size(); ++k)
        if (joins[k] >= 0) standing[joins[k]].push_back(strays[k]);
      std::vector<bool> taken(cluster_.size(), false);
      for (const auto& s : standing)
        for (int i : s) taken[i] = true;
      // The foot of each object on the face, its sides' points within 2 face_distance of the
      // face, goes with it: the points that are not the face inside its own outline.
      for (std::vector<int>& s : standing) {
        std::vector<Eigen::Vector2d> outline;
        for (int i : s) outline.push_back(in_plane(i));
        const std::vector<Eigen::Vector2d> own = ConvexHull2(std::move(outline));
        for (int i : subset) {
          if (taken[i] || cluster_.normals[i].dot(up) >= cos_face) continue;
          const double h = Height(plane, cluster_.points[i]);
          if (std::abs(h - top) > 2 * fd || !InsideHull(own, in_plane(i), -kFootMargin)) continue;
          s.push_back(i);
          taken[i] = true;
        }
        std::sort(s.begin(), s.end());
      }
      std::vector<int> below;
      for (int i : subset)
        if (!taken[i]) below.push_back(i);
      if (static_cast<int>(below.size()) < options_.min_points) continue;

      *out = Split(std::move(below), plane, level);  // faces beside this one: the same level
      // The part below that holds most of the face.
      int base = 0;
      size_t most = 0;
      for (size_t p = 0; p < out->size(); ++p) {
        const std::vector<int>& in = (*out)[p].indices;
        size_t count = 0;
        for (int i : face) count += std::binary_search(in.begin(), in.end(), i);
        if (count > most) {
          most = count;
          base = static_cast<int>(p);
        }
      }
      Eigen::Vector4d on_face = plane;
      on_face[3] -= top;
      for (std::vector<int>& s : standing) {
        const int first = static_cast<int>(out->size());
        std::vector<StackPart> parts = Split(std::move(s), on_face, level + 1);
        for (StackPart& part : parts) {
          if (part.resting_on < 0) {
            part.resting_on = base;
            part.face = face;
            part.message = "stands on a top face " + Millimetres(support_[3] - on_face[3]) +
                           " above the support";
          } else {
            part.resting_on += first;
          }
          out->push_back(std::move(part));
        }
      }
      return true;
    }
    return false;
  }

  const PointCloud& cluster_;
  const Eigen::Vector4d support_;  // the cluster's, for messages
  const StackOptions& options_;
};

}  // namespace

bool StackOptions::IsValid(std::string* error) const {
  std::string e;
  auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  if (!(face_angle > 0 && face_angle < M_PI / 2)) {
    e = Bad("face_angle", face_angle, "in (0, pi/2)");
  } else if (!positive(face_distance)) {
    e = Bad("face_distance", face_distance, "finite and > 0");
  } else if (!positive(min_height)) {
    e = Bad("min_height", min_height, "finite and > 0");
  } else if (!positive(tolerance)) {
    e = Bad("tolerance", tolerance, "finite and > 0");
  } else if (!positive(margin)) {
    e = Bad("margin", margin, "finite and > 0");
  } else if (!(min_feet_inside > 0 && min_feet_inside <= 1)) {
    e = Bad("min_feet_inside", min_feet_inside, "in (0, 1]");
  } else if (min_face_points < 1) {
    e = Bad("min_face_points", min_face_points, ">= 1");
  } else if (min_points < 1) {
    e = Bad("min_points", min_points, ">= 1");
  } else if (max_levels < 1) {
    e = Bad("max_levels", max_levels, ">= 1");
  }
  if (error) *error = e;
  return e.empty();
}

std::vector<StackPart> SplitStacked(const PointCloud& cluster, const Eigen::Vector4d& support,
                                    const StackOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("SplitStacked: " + error);
  if (!support.allFinite() || std::abs(support.head<3>().norm() - 1) > 1e-6) {
    throw std::invalid_argument(
        "SplitStacked: the support plane must be finite with a unit normal; got normal length " +
        std::to_string(support.head<3>().norm()));
  }
  if (cluster.has_normals() && cluster.normals.size() != cluster.points.size()) {
    throw std::invalid_argument("SplitStacked: the cluster has " +
                                std::to_string(cluster.normals.size()) + " normals for " +
                                std::to_string(cluster.points.size()) + " points");
  }
  std::vector<int> all(cluster.size());
  for (size_t i = 0; i < cluster.size(); ++i) all[i] = static_cast<int>(i);
  std::vector<StackPart> parts =
      Splitter(cluster, support, options).Split(std::move(all), support, 0);
  for (StackPart& p : parts) std::sort(p.indices.begin(), p.indices.end());
  return parts;
}

}  // namespace perception
