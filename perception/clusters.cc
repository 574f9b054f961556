#include "perception/clusters.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace perception {
namespace internal {
namespace {

std::string Bad(const std::string& field, double value, const std::string& rule) {
  return "ClusterOptions: " + field + " must be " + rule + "; got " + std::to_string(value);
}

struct Cluster {
  std::vector<int> indices;  // ascending
  bool on_border = false;
  double centroid_x = 0;
  double extent = 0;
};

}  // namespace
}  // namespace internal

double ClusterExtent(const PointCloud& cloud, const std::vector<int>& indices) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : indices) mean += cloud.points[i].cast<double>();
  mean /= static_cast<double>(indices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d q = cloud.points[i].cast<double>() - mean;
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Matrix3d R = eig.eigenvectors();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int i : indices) {
    const Eigen::Vector3d q = R.transpose() * (cloud.points[i].cast<double>() - mean);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).maxCoeff();
}

namespace internal {
namespace {

// A cell of EuclideanClusters' grid.
struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator<(const CellKey& o) const {
    return x != o.x ? x < o.x : (y != o.y ? y < o.y : z < o.z);
  }
};
struct CellKeyHash {
  size_t operator()(const CellKey& k) const {
    return static_cast<size_t>(static_cast<uint64_t>(k.x) * 73856093u ^
                               static_cast<uint64_t>(k.y) * 19349663u ^
                               static_cast<uint64_t>(k.z) * 83492791u);
  }
};

// The squared distance summed as FLANN's L2_Simple<float> sums it (PCL's kd-tree), so that
// points at the tolerance are neighbours exactly when PCL finds them.
float SquaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  float d = a[0] - b[0];
  float s = d * d;
  d = a[1] - b[1];
  s += d * d;
  d = a[2] - b[2];
  s += d * d;
  return s;
}

int Root(std::vector<int>* parent, int i) {
  auto& p = *parent;
  while (p[i] != i) i = p[i] = p[p[i]];  // path halving
  return i;
}

PointCloud Subset(const PointCloud& cloud, const std::vector<int>& indices) {
  PointCloud out;
  out.points.reserve(indices.size());
  for (int i : indices) out.points.push_back(cloud.points[i]);
  if (cloud.has_normals()) {
    out.normals.reserve(indices.size());
    for (int i : indices) out.normals.push_back(cloud.normals[i]);
  }
  return out;
}

}  // namespace
}  // namespace internal

bool TouchesViewBorder(const PointCloud& cloud, const std::vector<int>& indices,
                       const Eigen::Vector4d& b, double margin) {
  for (int i : indices) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!(p.z() > 0)) continue;
    const double u = p.x() / p.z(), v = p.y() / p.z();
    if (u < b[0] + margin || v < b[1] + margin || u > b[2] - margin || v > b[3] - margin) {
      return true;
    }
  }
  return false;
}

std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                double tolerance) {
  if (!std::isfinite(tolerance) || tolerance <= 0) {
    throw std::invalid_argument("EuclideanClusters: tolerance must be finite and > 0; got " +
                                std::to_string(tolerance));
  }
  using internal::CellKey;
  const int n = static_cast<int>(points.size());
  // PCL's limit: the tolerance as a float (extractEuclideanClusters takes one), squared in double
  // (KdTreeFLANN::radiusSearch), then a float; neighbours are strictly closer.
  const float tol = static_cast<float>(tolerance);
  const float r2 = static_cast<float>(static_cast<double>(tol) * tol);
  // Cells a little wider than the largest offset along an axis that a neighbour can have, float
  // rounding included, so that a point's neighbours are in its cell or the 26 around it.
  const double cell = std::sqrt(static_cast<double>(r2)) * (1 + 1e-5);
  std::vector<std::pair<CellKey, int>> keyed;
  keyed.reserve(points.size());
  for (int i = 0; i < n; ++i) {
    const Eigen::Array3d c = (points[i].cast<double>() / cell).array().floor();
    // Not finite, or too far out for the grid's integers: a cluster of its own.
    if (!c.allFinite() || c.abs().maxCoeff() > 1e15) continue;
    keyed.push_back({CellKey{static_cast<int64_t>(c[0]), static_cast<int64_t>(c[1]),
                             static_cast<int64_t>(c[2])},
                     i});
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return a.first == b.first ? a.second < b.second : a.first < b.first;
  });
  // Each cell's range in `keyed`.
  std::unordered_map<CellKey, std::pair<size_t, size_t>, internal::CellKeyHash> cells;
  for (size_t b = 0, e = 0; b < keyed.size(); b = e) {
    for (e = b + 1; e < keyed.size() && keyed[e].first == keyed[b].first;) ++e;
    cells.emplace(keyed[b].first, std::make_pair(b, e));
  }
  std::vector<int> parent(points.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto join = [&](int i, int j) {
    if (internal::SquaredDistance(points[i], points[j]) >= r2) return;
    const int a = internal::Root(&parent, i), b = internal::Root(&parent, j);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  for (const auto& [key, range] : cells) {
    const auto [b, e] = range;
    for (size_t u = b; u < e; ++u)
      for (size_t v = u + 1; v < e; ++v) join(keyed[u].second, keyed[v].second);
    // The 13 neighbours after this cell (the other 13 see it as theirs).
    for (int dx = 0; dx <= 1; ++dx)
      for (int dy = dx == 0 ? 0 : -1; dy <= 1; ++dy)
        for (int dz = dx == 0 && dy == 0 ? 1 : -1; dz <= 1; ++dz) {
          const auto other = cells.find(CellKey{key.x + dx, key.y + dy, key.z + dz});
          if (other == cells.end()) continue;
          const auto [ob, oe] = other->second;
          for (size_t u = b; u < e; ++u)
            for (size_t v = ob; v < oe; ++v) join(keyed[u].second, keyed[v].second);
        }
  }
  std::vector<std::vector<int>> out;
  std::vector<int> component(points.size(), -1);
  for (int i = 0; i < n; ++i) {
    int& c = component[internal::Root(&parent, i)];
    if (c < 0) {
      c = static_cast<int>(out.size());
      out.emplace_back();
    }
    out[c].push_back(i);
  }
  return out;
}

bool ClusterOptions::IsValid(std::string* error) const {
  using internal::Bad;
  std::string e;
  if (!std::isfinite(tolerance) || tolerance <= 0) {
    e = Bad("tolerance", tolerance, "finite and > 0");
  } else if (min_size < 1) {
    e = Bad("min_size", min_size, ">= 1");
  } else if (max_size < min_size) {
    e = Bad("max_size", max_size, ">= min_size (" + std::to_string(min_size) + ")");
  } else if (!std::isfinite(max_object_extent) || max_object_extent <= 0) {
    e = Bad("max_object_extent", max_object_extent, "finite and > 0");
  } else if (!std::isfinite(border_margin) || border_margin < 0) {
    e = Bad("border_margin", border_margin, "finite and >= 0");
  } else if (view_bounds && !view_bounds->allFinite()) {
    e = "view_bounds must be finite";
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

std::optional<Eigen::Vector4d> ViewBounds(const PointCloud& cloud) {
  std::optional<Eigen::Vector4d> b;
  for (const auto& p : cloud.points) {
    if (!(p.z() > 0)) continue;
    const double u = p.x() / p.z(), v = p.y() / p.z();
    if (!b) b = Eigen::Vector4d(u, v, u, v);
    (*b)[0] = std::min((*b)[0], u);
    (*b)[1] = std::min((*b)[1], v);
    (*b)[2] = std::max((*b)[2], u);
    (*b)[3] = std::max((*b)[3], v);
  }
  return b;
}

ClusterResult ClusterObjects(const PointCloud& above, const ClusterOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (above.has_normals() && above.normals.size() != above.size()) {
    throw std::invalid_argument("ClusterObjects: normals must be empty or one per point; got " +
                                std::to_string(above.normals.size()) + " normals for " +
                                std::to_string(above.size()) + " points");
  }
  ClusterResult r;
  // Small clusters are counted as noise below, large ones kept as obstacles.
  const std::vector<std::vector<int>> found = EuclideanClusters(above.points, options.tolerance);

  std::vector<internal::Cluster> objects, obstacles;
  std::vector<std::string> reasons_unsorted;
  size_t noise_points = 0, noise_clusters = 0;
  for (const auto& f : found) {
    if (f.size() < static_cast<size_t>(options.min_size)) {
      noise_points += f.size();
      ++noise_clusters;
      continue;
    }
    internal::Cluster c;
    c.indices = f;  // ascending
    for (int i : c.indices) c.centroid_x += above.points[i].x();
    c.centroid_x /= static_cast<double>(c.indices.size());
    c.extent = ClusterExtent(above, c.indices);
    const bool too_many = c.indices.size() > static_cast<size_t>(options.max_size);
    const bool too_large = c.extent > options.max_object_extent;
    c.on_border = options.view_bounds &&
                  TouchesViewBorder(above, c.indices, *options.view_bounds, options.border_margin);
    (too_many || too_large || c.on_border ? obstacles : objects).push_back(std::move(c));
  }
  auto order = [](const internal::Cluster& a, const internal::Cluster& b) {
    if (a.indices.size() != b.indices.size()) return a.indices.size() > b.indices.size();
    if (a.centroid_x != b.centroid_x) return a.centroid_x < b.centroid_x;
    return a.indices.front() < b.indices.front();
  };
  std::sort(objects.begin(), objects.end(), order);
  std::sort(obstacles.begin(), obstacles.end(), order);
  for (const auto& c : objects) {
    r.objects.push_back(internal::Subset(above, c.indices));
    r.object_indices.push_back(c.indices);
  }
  for (const auto& c : obstacles) {
    r.obstacles.push_back(internal::Subset(above, c.indices));
    r.obstacle_indices.push_back(c.indices);
    std::string why;
    if (c.indices.size() > static_cast<size_t>(options.max_size)) {
      why = std::to_string(c.indices.size()) + " points > max_size " +
            std::to_string(options.max_size);
    }
    if (c.extent > options.max_object_extent) {
      why += (why.empty() ? "" : "; ") + std::string("extent ") + std::to_string(c.extent) +
             " m > max_object_extent " + std::to_string(options.max_object_extent) + " m";
    }
    std::string reason = why.empty() ? "" : "too large to grasp: " + why;
    if (c.on_border) reason += std::string(reason.empty() ? "" : "; ") + "cut by the image border";
    r.obstacle_reasons.push_back(reason);
    r.obstacle_cut_only.push_back(why.empty() && c.on_border);
    r.obstacle_on_border.push_back(c.on_border);
  }
  r.view_bounds = options.view_bounds;
  r.message = std::to_string(above.size()) + " points -> " + std::to_string(r.objects.size()) +
              " objects, " + std::to_string(r.obstacles.size()) + " obstacles, " +
              std::to_string(noise_points) + " points in " + std::to_string(noise_clusters) +
              " clusters under min_size " + std::to_string(options.min_size) + " dropped";
  return r;
}

}  // namespace perception
