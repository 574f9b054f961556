#include "perception/clusters.h"

#include <pcl/PointIndices.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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

// The longest edge of the bounding box aligned with the cluster's principal axes: unlike an
// axis-aligned box it does not change when the object turns.
double Extent(const PointCloud& cloud, const std::vector<int>& indices) {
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

bool OnBorder(const PointCloud& cloud, const std::vector<int>& indices, const Eigen::Vector4d& b,
              double margin) {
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
  std::vector<pcl::PointIndices> found;
  if (!above.empty()) {
    auto points = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    points->resize(above.size());
    for (size_t i = 0; i < above.size(); ++i) (*points)[i].getVector3fMap() = above.points[i];
    // Unsorted neighbours: the clusters do not depend on their order (PCL sorts each cluster's
    // indices), and sorting them is costly.
    auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(/*sorted=*/false);
    tree->setInputCloud(points);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(options.tolerance);
    ec.setMinClusterSize(1);  // small ones are counted as noise below, large ones kept as obstacles
    ec.setMaxClusterSize(std::numeric_limits<int>::max());
    ec.setSearchMethod(tree);
    ec.setInputCloud(points);
    ec.extract(found);
  }

  std::vector<internal::Cluster> objects, obstacles;
  std::vector<std::string> reasons_unsorted;
  size_t noise_points = 0, noise_clusters = 0;
  for (const auto& f : found) {
    if (f.indices.size() < static_cast<size_t>(options.min_size)) {
      noise_points += f.indices.size();
      ++noise_clusters;
      continue;
    }
    internal::Cluster c;
    c.indices.assign(f.indices.begin(), f.indices.end());
    std::sort(c.indices.begin(), c.indices.end());
    for (int i : c.indices) c.centroid_x += above.points[i].x();
    c.centroid_x /= static_cast<double>(c.indices.size());
    c.extent = internal::Extent(above, c.indices);
    const bool too_many = c.indices.size() > static_cast<size_t>(options.max_size);
    const bool too_large = c.extent > options.max_object_extent;
    c.on_border = options.view_bounds && internal::OnBorder(above, c.indices, *options.view_bounds,
                                                             options.border_margin);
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
  }
  r.message = std::to_string(above.size()) + " points -> " + std::to_string(r.objects.size()) +
              " objects, " + std::to_string(r.obstacles.size()) + " obstacles, " +
              std::to_string(noise_points) + " points in " + std::to_string(noise_clusters) +
              " clusters under min_size " + std::to_string(options.min_size) + " dropped";
  return r;
}

}  // namespace perception
