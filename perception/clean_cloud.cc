#include "perception/clean_cloud.h"

#include <pcl/common/common.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace perception {
namespace internal {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr ToPcl(const std::vector<Eigen::Vector3f>& points) {
  auto c = std::make_shared<Cloud>();
  c->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) (*c)[i].getVector3fMap() = points[i];
  c->width = static_cast<std::uint32_t>(points.size());
  c->height = 1;
  c->is_dense = true;
  return c;
}

// pcl::VoxelGrid returns its input unchanged (with a warning) when the voxel count of the bounding
// box overflows int32. Its voxels are the global cells floor(p / leaf), so splitting the cloud at a
// voxel boundary and filtering the halves gives the same voxels: recurse until each part fits.
void VoxelFilter(const Cloud::Ptr& in, double leaf, Cloud* out) {
  if (in->empty()) return;
  const float l = static_cast<float>(leaf);
  const float inv = 1.0f / l;  // the float arithmetic VoxelGrid bins with
  auto cell = [inv](float v) { return static_cast<double>(std::floor(v * inv)); };
  Eigen::Vector4f lo, hi;
  pcl::getMinMax3D(*in, lo, hi);
  Eigen::Array3d span;  // voxel index range per axis
  for (int k = 0; k < 3; ++k) span[k] = cell(hi[k]) - cell(lo[k]);
  // +2 per axis covers VoxelGrid's own (max - min) / leaf + 1 count.
  if ((span + 2).prod() < static_cast<double>(std::numeric_limits<std::int32_t>::max()) ||
      span.maxCoeff() < 1) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(in);
    grid.setLeafSize(l, l, l);
    Cloud part;
    grid.filter(part);
    *out += part;
    return;
  }
  int axis = 0;
  span.maxCoeff(&axis);
  const double split = cell(lo[axis]) + std::floor(span[axis] / 2) + 1;  // both halves non-empty
  auto a = std::make_shared<Cloud>(), b = std::make_shared<Cloud>();
  for (const auto& p : *in) (cell(p.data[axis]) < split ? a : b)->push_back(p);
  VoxelFilter(a, leaf, out);
  VoxelFilter(b, leaf, out);
}

std::string Bad(const std::string& field, double value, const std::string& rule) {
  return "CleanOptions: " + field + " must be " + rule + "; got " + std::to_string(value);
}

}  // namespace
}  // namespace internal

bool CleanOptions::IsValid(std::string* error) const {
  using internal::Bad;
  std::string e;
  if (!std::isfinite(min_range) || min_range < 0) {
    e = Bad("min_range", min_range, "finite and >= 0");
  } else if (!std::isfinite(max_range) || max_range <= min_range) {
    e = Bad("max_range", max_range, "finite and > min_range (" + std::to_string(min_range) + ")");
  } else if (!std::isfinite(voxel_size) || voxel_size < 0) {
    e = Bad("voxel_size", voxel_size, "finite and >= 0 (0 skips the voxel grid)");
  } else if (outlier_mean_k < 0 || outlier_mean_k == 1) {
    e = Bad("outlier_mean_k", outlier_mean_k, "0 (skip) or >= 2");
  } else if (!std::isfinite(outlier_stddev) || outlier_stddev <= 0) {
    e = Bad("outlier_stddev", outlier_stddev, "finite and > 0");
  } else if (!std::isfinite(normal_radius) || normal_radius <= 0) {
    e = Bad("normal_radius", normal_radius, "finite and > 0");
  } else if (normal_k < 0 || normal_k == 1 || normal_k == 2) {
    e = Bad("normal_k", normal_k, "0 (use normal_radius) or >= 3");
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

CleanResult CleanCloud(const PointCloud& cloud, const CleanOptions& options) {
  using internal::Cloud;
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);

  CleanResult r;
  r.input = cloud.size();
  auto empty_after = [&r](const std::string& step) {
    r.message = "empty after " + step + " (input " + std::to_string(r.input) + " points)";
    return r;
  };

  // Crop by range from the sensor origin.
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(cloud.size());
  const double min2 = options.min_range * options.min_range;
  const double max2 = options.max_range * options.max_range;
  for (const auto& p : cloud.points) {
    const double d2 = p.cast<double>().squaredNorm();
    if (p.allFinite() && d2 >= min2 && d2 <= max2) kept.push_back(p);
  }
  r.after_crop = kept.size();
  if (kept.empty())
    return empty_after("the range crop [" + std::to_string(options.min_range) + ", " +
                       std::to_string(options.max_range) + "] m");

  Cloud::Ptr current = internal::ToPcl(kept);
  if (options.voxel_size > 0) {
    auto voxels = std::make_shared<Cloud>();
    internal::VoxelFilter(current, options.voxel_size, voxels.get());
    current = voxels;
  }
  r.after_voxel = current->size();

  if (options.outlier_mean_k > 0 && current->size() > static_cast<size_t>(options.outlier_mean_k)) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(current);
    sor.setMeanK(options.outlier_mean_k);
    sor.setStddevMulThresh(options.outlier_stddev);
    auto inliers = std::make_shared<Cloud>();
    sor.filter(*inliers);
    current = inliers;
  }
  r.after_outliers = current->size();
  if (current->empty()) return empty_after("outlier removal");

  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(current);
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  if (options.normal_k > 0) {
    ne.setKSearch(options.normal_k);
  } else {
    ne.setRadiusSearch(options.normal_radius);
  }
  ne.setViewPoint(0.f, 0.f, 0.f);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);

  r.cloud.points.reserve(current->size());
  r.cloud.normals.reserve(current->size());
  for (size_t i = 0; i < current->size(); ++i) {
    const Eigen::Vector3f p = (*current)[i].getVector3fMap();
    Eigen::Vector3f n = normals[i].getNormalVector3fMap();
    if (!n.allFinite() || n.squaredNorm() < 0.5f) {
      ++r.without_normal;
      continue;
    }
    n.normalize();
    // NormalEstimation already flips toward the viewpoint; repeat it so the contract holds even
    // if PCL's behaviour changes.
    if (n.dot(-p) < 0) n = -n;
    r.cloud.points.push_back(p);
    r.cloud.normals.push_back(n);
  }
  if (r.cloud.empty()) return empty_after("normal estimation (no point had enough neighbours)");
  r.message = std::to_string(r.input) + " points -> crop " + std::to_string(r.after_crop) +
              " -> voxel " + std::to_string(r.after_voxel) + " -> outliers " +
              std::to_string(r.after_outliers) + " -> " + std::to_string(r.cloud.size()) +
              " with normals (" + std::to_string(r.without_normal) + " without)";
  return r;
}

}  // namespace perception
