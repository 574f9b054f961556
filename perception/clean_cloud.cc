#include "perception/clean_cloud.h"

#include <pcl/common/common.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "model/parallel_for.h"
#include "model/stopwatch.h"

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

// Work chunks for `threads` threads: a few per thread so that uneven chunks even out.
int Chunks(size_t n, int threads) {
  if (threads < 1) {
    throw std::invalid_argument("CloudNeighbours: threads must be >= 1; got " +
                                std::to_string(threads));
  }
  return static_cast<int>(std::min<size_t>(n, threads == 1 ? 1 : 4 * threads));
}

std::string Bad(const std::string& field, double value, const std::string& rule) {
  return "CleanOptions: " + field + " must be " + rule + "; got " + std::to_string(value);
}

}  // namespace
}  // namespace internal

struct CloudNeighbours::Impl {
  internal::Cloud::Ptr cloud;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree;
};

CloudNeighbours::CloudNeighbours(std::vector<Eigen::Vector3f> points_C)
    : points_(std::move(points_C)), impl_(std::make_unique<Impl>()) {
  impl_->cloud = internal::ToPcl(points_);
  // Unsorted neighbours: neither a covariance nor a mean needs them in order, and sorting them
  // is costly.
  impl_->tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(/*sorted=*/false);
  if (!points_.empty()) impl_->tree->setInputCloud(impl_->cloud);
}

CloudNeighbours::~CloudNeighbours() = default;

void CloudNeighbours::CheckIndices(const std::vector<int>& indices, const char* caller) const {
  const int n = static_cast<int>(points_.size());
  for (int i : indices) {
    if (i < 0 || i >= n) {
      throw std::invalid_argument(std::string("CloudNeighbours::") + caller + ": index " +
                                  std::to_string(i) + " is no point's (" + std::to_string(n) +
                                  " points)");
    }
  }
}

std::vector<Eigen::Vector3f> CloudNeighbours::Normals(const std::vector<int>& indices,
                                                      double radius, int k, int threads) const {
  if (!std::isfinite(radius) || radius <= 0) {
    throw std::invalid_argument("CloudNeighbours::Normals: radius must be finite and > 0; got " +
                                std::to_string(radius));
  }
  if (k < 0 || k == 1 || k == 2) {
    throw std::invalid_argument(
        "CloudNeighbours::Normals: k must be 0 (use the radius) or >= 3; got " + std::to_string(k));
  }
  CheckIndices(indices, "Normals");
  std::vector<Eigen::Vector3f> out(indices.size(), Eigen::Vector3f::Zero());
  // Contiguous chunks, one NormalEstimation each over the shared (read-only) tree.
  const int chunks = internal::Chunks(indices.size(), threads);
  model::ParallelFor(chunks, threads, [&](int c) {
    const size_t begin = indices.size() * c / chunks, end = indices.size() * (c + 1) / chunks;
    if (begin == end) return;
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(impl_->cloud);
    ne.setIndices(std::make_shared<pcl::Indices>(indices.begin() + begin, indices.begin() + end));
    ne.setSearchMethod(impl_->tree);  // its input is the cloud already: not rebuilt
    if (k > 0) {
      ne.setKSearch(k);
    } else {
      ne.setRadiusSearch(radius);
    }
    ne.setViewPoint(0.f, 0.f, 0.f);
    pcl::PointCloud<pcl::Normal> normals;
    ne.compute(normals);  // one per index, in order
    for (size_t j = begin; j < end; ++j) {
      Eigen::Vector3f v = normals[j - begin].getNormalVector3fMap();
      if (!v.allFinite() || v.squaredNorm() < 0.5f) continue;
      v.normalize();
      // NormalEstimation already flips toward the viewpoint; repeat it so the contract holds
      // even if PCL's behaviour changes.
      if (v.dot(-points_[indices[j]]) < 0) v = -v;
      out[j] = v;
    }
  });
  return out;
}

std::vector<double> CloudNeighbours::MeanNeighbourDistances(const std::vector<int>& indices, int k,
                                                            int threads) const {
  if (k < 1) {
    throw std::invalid_argument("CloudNeighbours::MeanNeighbourDistances: k must be >= 1; got " +
                                std::to_string(k));
  }
  CheckIndices(indices, "MeanNeighbourDistances");
  std::vector<double> out(indices.size(), 0.0);
  if (points_.size() < 2) return out;
  const int want = std::min<int>(k + 1, static_cast<int>(points_.size()));  // the point itself too
  const int chunks = internal::Chunks(indices.size(), threads);
  model::ParallelFor(chunks, threads, [&](int c) {
    pcl::Indices found;
    std::vector<float> d2;
    for (size_t j = indices.size() * c / chunks; j < indices.size() * (c + 1) / chunks; ++j) {
      const int got = impl_->tree->nearestKSearch((*impl_->cloud)[indices[j]], want, found, d2);
      double sum = 0;
      int others = 0;
      for (int q = 0; q < got; ++q) {
        if (found[q] == indices[j]) continue;
        sum += std::sqrt(static_cast<double>(d2[q]));
        if (++others == k) break;
      }
      out[j] = others > 0 ? sum / others : 0.0;
    }
  });
  return out;
}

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

  model::Stopwatch watch;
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
  r.seconds_crop = watch.Lap();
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
  r.seconds_voxel = watch.Lap();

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
  r.seconds_outliers = watch.Lap();
  if (current->empty()) return empty_after("outlier removal");

  std::vector<Eigen::Vector3f> points(current->size());
  for (size_t i = 0; i < current->size(); ++i) points[i] = (*current)[i].getVector3fMap();
  if (!options.estimate_normals) {
    r.cloud.points = std::move(points);
    r.message = std::to_string(r.input) + " points -> crop " + std::to_string(r.after_crop) +
                " -> voxel " + std::to_string(r.after_voxel) +
                (options.outlier_mean_k > 0 ? " -> outliers " + std::to_string(r.after_outliers)
                                            : std::string()) +
                " (normals not estimated)";
    return r;
  }
  std::vector<int> all(points.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const std::vector<Eigen::Vector3f> normals =
      CloudNeighbours(points).Normals(all, options.normal_radius, options.normal_k);
  r.cloud.points.reserve(points.size());
  r.cloud.normals.reserve(points.size());
  r.seconds_normals = watch.Lap();
  for (size_t i = 0; i < points.size(); ++i) {
    if (normals[i].isZero()) {
      ++r.without_normal;
      continue;
    }
    r.cloud.points.push_back(points[i]);
    r.cloud.normals.push_back(normals[i]);
  }
  if (r.cloud.empty()) return empty_after("normal estimation (no point had enough neighbours)");
  r.message = std::to_string(r.input) + " points -> crop " + std::to_string(r.after_crop) +
              " -> voxel " + std::to_string(r.after_voxel) + " -> outliers " +
              std::to_string(r.after_outliers) + " -> " + std::to_string(r.cloud.size()) +
              " with normals (" + std::to_string(r.without_normal) + " without)";
  return r;
}

}  // namespace perception
