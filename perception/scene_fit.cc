#include "perception/scene_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <sstream>
#include <stdexcept>

#include "model/shapes.h"
#include "model/signed_distance.h"

namespace perception {
namespace internal {
namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace
}  // namespace internal

bool SceneFitOptions::IsValid(std::string* error) const {
  std::string e;
  auto stage = [&](const char* name, bool ok) {
    if (!ok && error) *error = std::string(name) + "." + e;
    return ok;
  };
  if (!stage("load", load.IsValid(&e)) || !stage("clean", clean.IsValid(&e)) ||
      !stage("support", support.IsValid(&e)) || !stage("cluster", cluster.IsValid(&e)) ||
      !stage("fit", fit.IsValid(&e)) || !stage("mesh", mesh.IsValid(&e))) {
    return false;
  }
  if (!(min_object_height >= 0) || !std::isfinite(min_object_height)) {
    if (error) {
      *error =
          "min_object_height must be finite and >= 0; got " + std::to_string(min_object_height);
    }
    return false;
  }
  if (!(relabel_distance >= 0) || !std::isfinite(relabel_distance)) {
    if (error) {
      *error = "relabel_distance must be finite and >= 0; got " + std::to_string(relabel_distance);
    }
    return false;
  }
  if (!(table_thickness > 0) || !std::isfinite(table_thickness)) {
    if (error) {
      *error = "table_thickness must be finite and > 0; got " + std::to_string(table_thickness);
    }
    return false;
  }
  if (error) error->clear();
  return true;
}

model::Primitive SupportBox(const PointCloud& cloud, const std::vector<int>& inliers,
                            const Eigen::Vector4d& plane, double thickness) {
  const Eigen::Vector3d n = plane.head<3>().normalized();
  if (inliers.empty()) throw std::invalid_argument("SupportBox: no inliers");
  // In-plane axes from the inliers' spread.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : inliers) mean += cloud.points.at(i).cast<double>();
  mean /= static_cast<double>(inliers.size());
  const Eigen::Vector3d u0 = n.unitOrthogonal(), v0 = n.cross(u0);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int i : inliers) {
    const Eigen::Vector3d d = cloud.points[i].cast<double>() - mean;
    const Eigen::Vector2d q(d.dot(u0), d.dot(v0));
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d major = es.eigenvectors().col(1);
  Eigen::Vector3d x = (major.x() * u0 + major.y() * v0).normalized();
  if (x.x() < 0) x = -x;  // a fixed sign, for stable files
  const Eigen::Vector3d y = n.cross(x);
  double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
  for (int i : inliers) {
    const Eigen::Vector3d d = cloud.points[i].cast<double>() - mean;
    lo_x = std::min(lo_x, d.dot(x));
    hi_x = std::max(hi_x, d.dot(x));
    lo_y = std::min(lo_y, d.dot(y));
    hi_y = std::max(hi_y, d.dot(y));
  }
  // The centre on the plane (mean projected onto it), then half the thickness below.
  Eigen::Vector3d c = mean + 0.5 * (lo_x + hi_x) * x + 0.5 * (lo_y + hi_y) * y;
  c -= (n.dot(c) + plane[3]) * n;
  c -= 0.5 * thickness * n;
  Eigen::Isometry3d X_CP = Eigen::Isometry3d::Identity();
  X_CP.linear().col(0) = x;
  X_CP.linear().col(1) = y;
  X_CP.linear().col(2) = n;
  X_CP.translation() = c;
  return model::Primitive{
      "top", model::Box(std::max(hi_x - lo_x, 1e-3), std::max(hi_y - lo_y, 1e-3), thickness), X_CP,
      static_cast<int>(inliers.size()), std::nullopt};
}

// The labels are SceneObstacleMap's owners as they are.
static_assert(kSupport == kSupportOwner && kUnassigned < 0 && kObstacle < 0);

SceneFitResult FitCloud(const PointCloud& input, const SceneFitOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("SceneFitOptions: " + error);
  SceneFitResult r;
  std::ostringstream msg;
  auto t0 = std::chrono::steady_clock::now();
  r.clean = CleanCloud(input, options.clean);
  r.cloud = std::move(r.clean.cloud);
  r.clean.cloud = PointCloud{};
  r.seconds_clean = internal::Since(t0);
  msg << "clean: " << r.clean.message << "\n";

  t0 = std::chrono::steady_clock::now();
  r.support = FindSupport(r.cloud, options.support);
  r.seconds_support = internal::Since(t0);
  msg << "support: " << r.support.message << "\n";
  r.labels.assign(r.cloud.size(), kUnassigned);
  for (int i : r.support.inliers) r.labels[i] = kSupport;

  t0 = std::chrono::steady_clock::now();
  ClusterOptions cluster = options.cluster;
  if (!cluster.view_bounds && options.border_rule) cluster.view_bounds = ViewBounds(r.cloud);
  r.clusters = ClusterObjects(r.support.above, cluster);
  r.seconds_cluster = internal::Since(t0);
  msg << "objects: " << r.clusters.message << "\n";
  for (const auto& indices : r.clusters.obstacle_indices) {
    for (int k : indices) r.labels[r.support.above_indices[k]] = kObstacle;
  }
  const std::optional<Eigen::Vector4d> plane =
      r.support.found ? std::optional<Eigen::Vector4d>(r.support.plane) : std::nullopt;

  r.scene.frame = "sensor";
  int unfitted = 0, flat = 0;
  for (size_t i = 0; i < r.clusters.objects.size(); ++i) {
    FittedObject o;
    o.cloud = std::move(r.clusters.objects[i]);
    if (plane) {
      // Too flat to grasp (a sheet on the table, the table's noisy edge): an obstacle.
      std::vector<double> heights;
      for (const auto& p : o.cloud.points)
        heights.push_back(plane->head<3>().dot(p.cast<double>()) + (*plane)[3]);
      const size_t k = heights.size() * 95 / 100;
      std::nth_element(heights.begin(), heights.begin() + k, heights.end());
      if (heights[k] < options.min_object_height) {
        ++flat;
        for (int idx : r.clusters.object_indices[i])
          r.labels[r.support.above_indices[idx]] = kObstacle;
        msg << "cluster " << i + 1 << " (" << o.cloud.size() << " points): too flat to grasp ("
            << heights[k] * 1e3 << " mm high)\n";
        continue;
      }
    }
    t0 = std::chrono::steady_clock::now();
    o.fit = FitPrimitives(o.cloud, plane, options.fit);
    r.seconds_fit += internal::Since(t0);
    if (o.fit.primitives.empty()) {
      ++unfitted;
      msg << "cluster " << i + 1 << " (" << o.cloud.size() << " points): " << o.fit.message << "\n";
      continue;  // its points stay unassigned: they go to the obstacle map
    }
    const int index = static_cast<int>(r.objects.size());
    for (int k : r.clusters.object_indices[i]) r.labels[r.support.above_indices[k]] = index;
    // The object's foot: points within relabel_distance of its primitives that the support's
    // RANSAC took as table inliers (those within its distance threshold of the plane) or that no
    // cluster took. As obstacles they would wall the object's base in.
    {
      Eigen::AlignedBox3d box;
      for (const auto& p : o.cloud.points) box.extend(p.cast<double>());
      box.min().array() -= 2 * options.relabel_distance;
      box.max().array() += 2 * options.relabel_distance;
      for (size_t k = 0; k < r.cloud.size(); ++k) {
        if (r.labels[k] != kSupport && r.labels[k] != kUnassigned) continue;
        const Eigen::Vector3d p = r.cloud.points[k].cast<double>();
        if (!box.contains(p)) continue;
        for (const auto& prim : o.fit.primitives) {
          if (model::SignedDistance(prim, p) < options.relabel_distance) {
            r.labels[k] = index;
            ++o.relabelled;
            break;
          }
        }
      }
    }
    model::SceneObject so;
    so.name = "object_" + std::to_string(index + 1);
    so.primitives = o.fit.primitives;
    msg << so.name << ": " << o.fit.message << "\n";
    if (options.build_meshes) {
      t0 = std::chrono::steady_clock::now();
      o.mesh = BuildObjectMesh(o.cloud, o.fit.primitives, plane, options.mesh);
      r.seconds_mesh += internal::Since(t0);
      msg << so.name << " mesh: " << o.mesh.message << "\n";
    }
    r.scene.objects.push_back(std::move(so));
    r.objects.push_back(std::move(o));
  }
  r.clusters.objects.clear();
  r.clusters.obstacles.clear();
  if (r.support.found) {
    model::SceneObject table;
    table.name = "table";
    table.material = "wood";
    table.primitives.push_back(
        SupportBox(r.cloud, r.support.inliers, r.support.plane, options.table_thickness));
    r.scene.obstacles.push_back(std::move(table));
  }
  r.support.above = PointCloud{};
  msg << r.scene.objects.size() << " objects fitted";
  if (unfitted > 0) msg << ", " << unfitted << " clusters without a primitive";
  if (flat > 0) msg << ", " << flat << " too flat to grasp";
  r.message = msg.str();
  return r;
}

SceneFitResult FitSceneFile(const std::string& path, const SceneFitOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("SceneFitOptions: " + error);
  const auto t0 = std::chrono::steady_clock::now();
  LoadResult load = LoadCloud(path, options.load);
  const double seconds_load = internal::Since(t0);
  // Only an image has a border: a scan centred on its object (unorganized) touches its own
  // bounds everywhere.
  SceneFitOptions o = options;
  o.border_rule = options.border_rule && load.organized;
  SceneFitResult r = FitCloud(load.cloud, o);
  r.scene.source_path = path;
  load.cloud = PointCloud{};
  r.load = std::move(load);
  r.seconds_load = seconds_load;
  r.message = "load: " + r.load.message + "\n" + r.message;
  return r;
}

}  // namespace perception
