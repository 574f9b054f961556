#include "perception/support_plane.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "perception/planar_hull.h"

namespace perception {
namespace internal {
namespace {

std::string Bad(const std::string& field, double value, const std::string& rule) {
  return "SupportOptions: " + field + " must be " + rule + "; got " + std::to_string(value);
}

struct Candidate {
  Eigen::Vector4d plane;
  std::vector<int> inliers;  // indices into the input cloud
  double tilt = 0;
  size_t above = 0;
  size_t feet = 0;
  bool qualifies = false;
};

// The points standing on `plane` on each side (first: its positive side): points of `cloud` that
// are no plane's inlier, at height in (min_height, foot_height], whose projection is inside the
// plane's inliers' convex hull by at least foot_margin.
std::pair<size_t, size_t> CountFeet(const PointCloud& cloud, const Candidate& c,
                                    const std::vector<bool>& on_a_plane, const SupportOptions& o) {
  const Eigen::Vector3d n = c.plane.head<3>();
  const PlaneCoordinates in_plane(n);
  std::vector<Eigen::Vector2d> projected;
  projected.reserve(c.inliers.size());
  for (int i : c.inliers) projected.push_back(in_plane(cloud.points[i]));
  const std::vector<Eigen::Vector2d> hull = ConvexHull2(std::move(projected));
  if (hull.size() < 3) return {0, 0};
  std::pair<size_t, size_t> feet{0, 0};
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (on_a_plane[i]) continue;
    const double h = Height(c.plane, cloud.points[i]);
    const double a = std::abs(h);
    if (!(a > o.min_height && a <= o.foot_height)) continue;
    if (!InsideHull(hull, in_plane(cloud.points[i]), o.foot_margin)) continue;
    ++(h > 0 ? feet.first : feet.second);
  }
  return feet;
}

}  // namespace
}  // namespace internal

bool SupportOptions::IsValid(std::string* error) const {
  using internal::Bad;
  std::string e;
  if (!std::isfinite(distance_threshold) || distance_threshold <= 0) {
    e = Bad("distance_threshold", distance_threshold, "finite and > 0");
  } else if (!(normal_distance_weight >= 0 && normal_distance_weight <= 1)) {
    e = Bad("normal_distance_weight", normal_distance_weight, "in [0, 1]");
  } else if (max_iterations < 1) {
    e = Bad("max_iterations", max_iterations, ">= 1");
  } else if (max_planes < 1) {
    e = Bad("max_planes", max_planes, ">= 1");
  } else if (!(min_inlier_fraction > 0 && min_inlier_fraction <= 1)) {
    e = Bad("min_inlier_fraction", min_inlier_fraction, "in (0, 1]");
  } else if (!(max_tilt >= 0 && max_tilt <= M_PI)) {
    e = Bad("max_tilt", max_tilt, "in [0, pi] rad");
  } else if (!up_C.allFinite() || up_C.norm() < 1e-12) {
    e = "SupportOptions: up_C must be finite and non-zero; got [" + std::to_string(up_C.x()) +
        ", " + std::to_string(up_C.y()) + ", " + std::to_string(up_C.z()) + "]";
  } else if (!std::isfinite(min_height) || min_height < 0) {
    e = Bad("min_height", min_height, "finite and >= 0");
  } else if (!std::isfinite(max_height) || max_height <= min_height) {
    e = Bad("max_height", max_height,
            "finite and > min_height (" + std::to_string(min_height) + ")");
  } else if (min_feet < 0) {
    e = Bad("min_feet", min_feet, ">= 0");
  } else if (!std::isfinite(foot_height) || foot_height <= min_height) {
    e = Bad("foot_height", foot_height,
            "finite and > min_height (" + std::to_string(min_height) + ")");
  } else if (!std::isfinite(foot_margin) || foot_margin < 0) {
    e = Bad("foot_margin", foot_margin, "finite and >= 0");
  } else if (!(parallel_tolerance >= 0 && parallel_tolerance <= M_PI / 2)) {
    e = Bad("parallel_tolerance", parallel_tolerance, "in [0, pi/2] rad");
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

SupportResult FindSupport(const PointCloud& cloud, const SupportOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (!cloud.empty() && cloud.normals.size() != cloud.size()) {
    throw std::invalid_argument("FindSupport: the cloud needs one normal per point; got " +
                                std::to_string(cloud.normals.size()) + " normals for " +
                                std::to_string(cloud.size()) + " points");
  }
  SupportResult r;
  const size_t n = cloud.size();
  const Eigen::Vector3d up = options.up_C.normalized();
  const size_t min_inliers =
      static_cast<size_t>(std::ceil(options.min_inlier_fraction * static_cast<double>(n)));

  auto points = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  points->resize(n);
  normals->resize(n);
  for (size_t i = 0; i < n; ++i) {
    (*points)[i].getVector3fMap() = cloud.points[i];
    (*normals)[i].getNormalVector3fMap() = cloud.normals[i];
  }

  std::vector<internal::Candidate> tried;
  auto remaining = std::make_shared<pcl::Indices>(n);
  for (size_t i = 0; i < n; ++i) (*remaining)[i] = static_cast<int>(i);
  for (int k = 0; k < options.max_planes && remaining->size() >= std::max<size_t>(3, min_inliers);
       ++k) {
    pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;  // random = false: seed 12345
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_NORMAL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setNormalDistanceWeight(options.normal_distance_weight);
    seg.setDistanceThreshold(options.distance_threshold);
    seg.setMaxIterations(options.max_iterations);
    seg.setInputCloud(points);
    seg.setInputNormals(normals);
    seg.setIndices(remaining);
    pcl::PointIndices found;
    pcl::ModelCoefficients coefficients;
    seg.segment(found, coefficients);
    if (found.indices.size() < min_inliers || coefficients.values.size() != 4) break;

    internal::Candidate c;
    for (int j = 0; j < 4; ++j) c.plane[j] = coefficients.values[j];
    const double norm = c.plane.head<3>().norm();
    if (!(norm > 0) || !c.plane.allFinite()) break;
    c.plane /= norm;
    if (c.plane[3] < 0) c.plane = -c.plane;  // the sensor origin on the positive side
    c.inliers.assign(found.indices.begin(), found.indices.end());
    std::sort(c.inliers.begin(), c.inliers.end());
    // Remove this plane's inliers from the points the next plane is searched in.
    auto next = std::make_shared<pcl::Indices>();
    std::set_difference(remaining->begin(), remaining->end(), c.inliers.begin(), c.inliers.end(),
                        std::back_inserter(*next));
    remaining = next;
    tried.push_back(std::move(c));
  }

  // Each plane oriented up, and whether objects stand on it.
  const bool by_objects = options.up_side == SupportOptions::UpSide::kObjects;
  std::vector<bool> on_a_plane(n, false);
  for (const auto& c : tried) {
    for (int i : c.inliers) on_a_plane[i] = true;
  }
  std::string summary;
  for (size_t k = 0; k < tried.size(); ++k) {
    auto& c = tried[k];
    const auto [feet_up, feet_down] = internal::CountFeet(cloud, c, on_a_plane, options);
    c.feet = feet_up;
    if (by_objects && !options.sensor_sees_top && feet_down > feet_up) {
      c.plane = -c.plane;
      c.feet = feet_down;
    }
    c.tilt = std::acos(std::clamp(c.plane.head<3>().dot(up), -1.0, 1.0));
    const bool level = options.max_tilt >= M_PI || c.tilt <= options.max_tilt;
    const bool carries = c.feet >= static_cast<size_t>(options.min_feet);
    c.qualifies = level && carries;
    if (c.qualifies && !by_objects) {
      for (const auto& p : cloud.points) {
        const double h = Height(c.plane, p);
        if (h > options.min_height && h <= options.max_height) ++c.above;
      }
    }
    summary += (k == 0 ? "" : "; ") + std::string("plane ") + std::to_string(k) + ": " +
               std::to_string(c.inliers.size()) + " inliers, tilt " +
               std::to_string(c.tilt * 180.0 / M_PI) + " deg, " + std::to_string(c.feet) + " feet" +
               (!level       ? " (too tilted)"
                : !carries   ? " (nothing stands on it)"
                : by_objects ? ""
                             : ", " + std::to_string(c.above) + " points above");
  }
  const internal::Candidate* best = nullptr;
  for (const auto& c : tried) {
    if (!c.qualifies) continue;
    const size_t score = by_objects ? c.feet : c.above;
    const size_t best_score = best == nullptr ? 0 : by_objects ? best->feet : best->above;
    if (best == nullptr || score > best_score ||
        (score == best_score && c.inliers.size() > best->inliers.size())) {
      best = &c;
    }
  }
  std::string why = by_objects ? "most feet" : "most points above";
  if (best != nullptr) {
    // Of parallel planes that objects stand on, the highest: a table above a floor.
    const internal::Candidate* top = best;
    int parallel = 1;
    for (const auto& c : tried) {
      if (!c.qualifies || &c == best) continue;
      if (c.plane.head<3>().dot(best->plane.head<3>()) < std::cos(options.parallel_tolerance)) {
        continue;
      }
      ++parallel;
      // The height of c's inliers' centroid above the current top plane.
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int i : c.inliers) mean += cloud.points[i].cast<double>();
      mean /= static_cast<double>(c.inliers.size());
      if (top->plane.head<3>().dot(mean) + top->plane[3] > 0) top = &c;
    }
    if (parallel > 1) {
      why = "the highest of " + std::to_string(parallel) + " parallel planes with feet";
      best = top;
    }
  }

  if (best == nullptr) {
    r.above = cloud;
    r.above_indices.resize(n);
    for (size_t i = 0; i < n; ++i) r.above_indices[i] = static_cast<int>(i);
    r.message = "no supporting plane among " + std::to_string(n) +
                " points (need >= " + std::to_string(min_inliers) +
                " inliers, tilt <= " + std::to_string(options.max_tilt * 180.0 / M_PI) +
                " deg and >= " + std::to_string(options.min_feet) + " feet)" +
                (summary.empty() ? "" : ": " + summary) + "; all points kept as above";
    return r;
  }
  r.found = true;
  r.plane = best->plane;
  r.inliers = best->inliers;
  r.above.points.reserve(best->above);
  r.above.normals.reserve(best->above);
  for (size_t i = 0; i < n; ++i) {
    const double h = Height(r.plane, cloud.points[i]);
    if (h > options.min_height && h <= options.max_height) {
      r.above.points.push_back(cloud.points[i]);
      r.above.normals.push_back(cloud.normals[i]);
      r.above_indices.push_back(static_cast<int>(i));
    }
  }
  r.message = "support plane " + std::to_string(best - tried.data()) + " (" + why + ") of " +
              std::to_string(tried.size()) + ": " + summary;
  return r;
}

SupportResult SplitBySupport(const PointCloud& cloud, const Eigen::Vector4d& plane,
                             const SupportOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const double norm = plane.head<3>().norm();
  if (!plane.allFinite() || !(norm > 0)) {
    throw std::invalid_argument(
        "SplitBySupport: the plane must be finite with a non-zero normal; "
        "got [" +
        std::to_string(plane[0]) + ", " + std::to_string(plane[1]) + ", " +
        std::to_string(plane[2]) + ", " + std::to_string(plane[3]) + "]");
  }
  const bool with_normals = cloud.normals.size() == cloud.size();
  SupportResult r;
  r.found = true;
  r.plane = plane / norm;
  // Up: the sensor origin on the positive side, or as given (toward the objects).
  if (options.up_side == SupportOptions::UpSide::kSensor && r.plane[3] < 0) r.plane = -r.plane;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const double h = Height(r.plane, cloud.points[i]);
    if (std::abs(h) <= options.distance_threshold) r.inliers.push_back(static_cast<int>(i));
    if (h > options.min_height && h <= options.max_height) {
      r.above.points.push_back(cloud.points[i]);
      if (with_normals) r.above.normals.push_back(cloud.normals[i]);
      r.above_indices.push_back(static_cast<int>(i));
    }
  }
  r.message = std::to_string(r.inliers.size()) + " inliers within " +
              std::to_string(options.distance_threshold * 1e3) + " mm, " +
              std::to_string(r.above.size()) + " points above";
  return r;
}

}  // namespace perception
