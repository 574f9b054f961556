#include "perception/scene_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "model/parallel_for.h"
#include "model/shapes.h"
#include "model/signed_distance.h"
#include "model/stopwatch.h"
#include "perception/convex_split.h"
#include "perception/object_split.h"
#include "perception/planar_hull.h"
#include "perception/stack_split.h"

namespace perception {
namespace internal {
namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// "[x, y, z]", for messages.
std::string Bracketed(const Eigen::Vector3d& v) {
  return "[" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) +
         "]";
}

// Every position of `r` moved by `t` (the fit ran with the sensor at the origin; the results go
// back to the cloud's frame).
void Translate(const Eigen::Vector3d& t, SceneFitResult* r) {
  const Eigen::Vector3f tf = t.cast<float>();
  auto points = [&](std::vector<Eigen::Vector3f>* v) {
    for (auto& p : *v) p += tf;
  };
  auto primitives = [&](std::vector<model::Primitive>* v) {
    for (auto& p : *v) p.X_WP.pretranslate(t);
  };
  for (auto* list : {&r->scene.objects, &r->scene.obstacles}) {
    for (auto& o : *list) primitives(&o.primitives);
  }
  for (auto& o : r->objects) {
    points(&o.cloud.points);
    primitives(&o.fit.primitives);
    for (auto& v : o.mesh.mesh_C.vertices) v += t;
    if (o.support_plane) (*o.support_plane)[3] -= o.support_plane->head<3>().dot(t);
  }
  points(&r->cloud.points);
  if (r->support.found) r->support.plane[3] -= r->support.plane.head<3>().dot(t);
}

}  // namespace
}  // namespace internal

bool LooksLikeCameraImage(const std::vector<Eigen::Vector3f>& points) {
  if (points.empty()) return false;
  size_t behind = 0;
  std::vector<double> angles;
  angles.reserve(points.size());
  for (const auto& p : points) {
    if (!(p.z() > 0)) ++behind;
    angles.push_back(std::atan2(std::hypot(static_cast<double>(p.x()), static_cast<double>(p.y())),
                                static_cast<double>(p.z())));
  }
  if (static_cast<double>(behind) > 0.01 * static_cast<double>(points.size())) return false;
  const size_t k = angles.size() * 95 / 100;
  std::nth_element(angles.begin(), angles.begin() + k, angles.end());
  return angles[k] <= 50.0 * M_PI / 180.0;
}

bool SceneFitOptions::IsValid(std::string* error) const {
  std::string e;
  // "CleanOptions: voxel_size must be ..." becomes "clean.voxel_size must be ...".
  auto stage = [&](const char* name, bool ok) {
    if (!ok && error) {
      const size_t colon = e.find("Options: ");
      *error = std::string(name) + "." + (colon == std::string::npos ? e : e.substr(colon + 9));
    }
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
  if (threads < 1) {
    if (error) *error = "threads must be >= 1; got " + std::to_string(threads);
    return false;
  }
  if (support_sample_points < 0) {
    if (error) {
      *error = "support_sample_points must be >= 0 (0: all points); got " +
               std::to_string(support_sample_points);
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

namespace internal {
namespace {

// One object to be: a cluster, or a part of one that a split made.
struct Entry {
  FittedObject object;                   // its points; once fitted, its fit and mesh
  std::vector<int> indices;              // of its points in SupportResult::above_indices
  double flat_height = -1;               // >= 0: too flat to grasp, this high
  std::string source;                    // "cluster 3", "obstacle 1": where it is from, for people
  std::optional<Eigen::Vector4d> plane;  // the plane it stands on
  std::vector<int> face;                 // the top face it stands on (as `indices`), if any
  std::string stacked;                   // why it was split off at a face, or empty
  std::string below;                     // what the face is of when no object is, or empty
  std::string touching;                  // why it was split off beside others, or empty
};

// The entry of `parent`'s points `part` (indices into its cloud), on its plane.
Entry PartOf(const Entry& parent, const std::vector<int>& part) {
  Entry e;
  for (int k : part) {
    e.object.cloud.points.push_back(parent.object.cloud.points[k]);
    e.object.cloud.normals.push_back(parent.object.cloud.normals[k]);
    e.indices.push_back(parent.indices[k]);
  }
  e.source = parent.source;
  e.plane = parent.plane;
  e.face = parent.face;
  e.stacked = parent.stacked;
  e.below = parent.below;
  return e;
}

// The entry of `whole`'s points that SplitStacked made `part` of, on the plane it stands on.
Entry OfStackPart(const Entry& whole, StackPart part) {
  Entry e = PartOf(whole, part.indices);
  e.plane = part.support;
  for (int k : part.face) e.face.push_back(whole.indices[k]);
  e.stacked = std::move(part.message);
  return e;
}

// How many of the entry's points its primitives' inliers are.
size_t Explained(const FitResult& fit) {
  size_t n = 0;
  for (const auto& inliers : fit.primitive_inliers) n += inliers.size();
  return n;
}

// The fitted entry `e` split into the convex pieces that stand on its plane (SplitConvex, plain,
// then with extended convexity), each fitted, when their primitives' inliers are at least
// kCreaseGain of its points more than its own primitives'; empty otherwise. A cluster that is
// one object is as well explained whole as in pieces; one large primitive over several objects
// explains 60-85% of their points, their own primitives 90% and more.
constexpr double kCreaseGain = 0.05;
std::vector<Entry> SplitAtCreases(const Entry& e, const FitOptions& fit,
                                  ConvexSplitOptions convex) {
  const size_t n = e.object.cloud.size();
  const double wanted = static_cast<double>(Explained(e.object.fit)) + kCreaseGain * n;
  for (bool extended : {false, true}) {
    convex.extended_convexity = extended;
    std::vector<ConvexPart> parts = SplitConvex(e.object.cloud, *e.plane, convex);
    if (parts.size() < 2) continue;
    std::vector<Entry> out;
    size_t explained = 0;
    for (ConvexPart& part : parts) {
      Entry p = PartOf(e, part.indices);
      p.object.fit = FitPrimitives(p.object.cloud, p.plane, fit);
      p.object.fit.message = part.message + ": " + p.object.fit.message;
      explained += Explained(p.object.fit);
      out.push_back(std::move(p));
    }
    if (static_cast<double>(explained) >= wanted) return out;
  }
  return {};
}

// Adds the fitted entry `e` to r as the next object: labels its points, and the support or
// unclustered points at its foot, and says what it rests on.
void AddObject(const SceneFitOptions& options, Entry* e, SceneFitResult* r,
               std::ostringstream* msg) {
  FittedObject& o = e->object;
  const int index = static_cast<int>(r->objects.size());
  o.support_plane = e->plane;
  if (!e->face.empty()) {
    // The object below: the one that took most of the face's points.
    std::vector<int> votes(index, 0);
    for (int k : e->face) {
      const int label = r->labels[r->support.above_indices[k]];
      if (label >= 0 && label < index) ++votes[label];
    }
    const auto most = std::max_element(votes.begin(), votes.end());
    if (most != votes.end() && *most > 0) o.resting_on = static_cast<int>(most - votes.begin());
    o.fit.message = e->stacked + " (" +
                    (o.resting_on >= 0  ? "object_" + std::to_string(o.resting_on + 1) + "'s"
                     : e->below.empty() ? "points no object took"
                                        : e->below) +
                    "): " + o.fit.message;
  }
  for (int k : e->indices) r->labels[r->support.above_indices[k]] = index;
  // The object's foot: points within relabel_distance of its primitives that the support's
  // RANSAC took as table inliers (those within its distance threshold of the plane) or that no
  // cluster took. As obstacles they would wall the object's base in.
  Eigen::AlignedBox3d box;
  for (const auto& p : o.cloud.points) box.extend(p.cast<double>());
  box.min().array() -= 2 * options.relabel_distance;
  box.max().array() += 2 * options.relabel_distance;
  for (size_t k = 0; k < r->cloud.size(); ++k) {
    if (r->labels[k] != kSupport && r->labels[k] != kUnassigned) continue;
    const Eigen::Vector3d p = r->cloud.points[k].cast<double>();
    if (!box.contains(p)) continue;
    for (const auto& prim : o.fit.primitives) {
      if (model::SignedDistance(prim, p) < options.relabel_distance) {
        r->labels[k] = index;
        ++o.relabelled;
        break;
      }
    }
  }
  model::SceneObject so;
  so.name = "object_" + std::to_string(index + 1);
  so.primitives = o.fit.primitives;
  if (o.resting_on >= 0) so.rests_on = r->scene.objects[o.resting_on].name;
  *msg << so.name << ": " << o.fit.message << "\n";
  if (options.build_meshes) *msg << so.name << " mesh: " << o.mesh.message << "\n";
  r->scene.objects.push_back(std::move(so));
  r->objects.push_back(std::move(o));
}

// FitCloud with the sensor at the origin of `input`'s frame (`sensor_known`: given, not assumed).
SceneFitResult FitAtOrigin(const PointCloud& input, const SceneFitOptions& options,
                           bool sensor_known) {
  SceneFitResult r;
  std::ostringstream msg;
  // Stage 2 without outlier removal and normals: both are per-point statistics of the
  // neighbourhood, needed only off the support plane; they are done below on those points, with
  // the cloud-wide statistics CleanCloud uses.
  auto t0 = std::chrono::steady_clock::now();
  CleanOptions clean = options.clean;
  clean.outlier_mean_k = 0;
  clean.estimate_normals = false;
  r.clean = CleanCloud(input, clean);
  std::vector<Eigen::Vector3f> points = std::move(r.clean.cloud.points);
  r.clean.cloud = PointCloud{};
  // How up is decided (SceneFitOptions::up_C): a camera image keeps the support options given.
  r.camera_image = LooksLikeCameraImage(points);
  SupportOptions support = options.support;
  std::string up_rule = "up: the sensor's side (a camera image)";
  if (options.up_C) {
    support.up_C = *options.up_C;
    support.max_tilt = options.up_hint_tilt;
    support.up_side = SupportOptions::UpSide::kObjects;
    support.sensor_sees_top = sensor_known;
    up_rule = "up: the objects' side, within " + std::to_string(options.up_hint_tilt * 180 / M_PI) +
              " deg of --up";
  } else if (!r.camera_image) {
    support.max_tilt = M_PI;
    support.up_side = SupportOptions::UpSide::kObjects;
    support.sensor_sees_top = sensor_known;
    support.max_planes = std::max(support.max_planes, 6);
    support.normal_distance_weight = std::min(support.normal_distance_weight, 0.03);
    // Feet keep walls and lone faces out, so a smaller table qualifies (a bin's floor among its
    // walls, a table seen past a floor).
    support.min_inlier_fraction = std::min(support.min_inlier_fraction, 0.03);
    up_rule = std::string("up: the objects' side") + (sensor_known ? ", facing the sensor" : "") +
              " (not a camera image from the sensor)";
  }
  model::Stopwatch watch;
  auto neighbours = std::make_unique<CloudNeighbours>(points);
  size_t n = points.size();
  // The median distance to the nearest neighbour of up to 1000 points, and whether it is over 1.5
  // voxels: a sparse cloud (a laser scan) rather than one the voxel grid thinned.
  const double dense = std::max(options.clean.voxel_size, 1e-3);
  auto median_spacing = [&] {
    std::vector<int> probe;
    for (size_t i = 0; i < n; i += std::max<size_t>(1, n / 1000))
      probe.push_back(static_cast<int>(i));
    std::vector<double> d = neighbours->MeanNeighbourDistances(probe, 1, 1);
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    return d[d.size() / 2];
  };
  double spacing = -1;  // median_spacing() of the points, once measured (< 0: not yet)
  if (!r.camera_image && n > 1) spacing = median_spacing();
  // Only a sparse cloud's rows can lie farther apart than the normals' radius (a camera image's
  // neighbourhoods are patches of its pixel grid): there the radius may widen.
  const double normal_max_radius = spacing > 1.5 * dense ? options.clean.normal_max_radius : 0.0;
  // A sample (every stride-th point) for the cloud-wide statistics and for stage 3: RANSAC's cost
  // grows with the points it scores, and a plane needs far fewer than a frame has.
  const size_t stride =
      options.support_sample_points > 0
          ? std::max<size_t>(1, (n + options.support_sample_points - 1) /
                                    static_cast<size_t>(options.support_sample_points))
          : 1;
  std::vector<int> sample;
  for (size_t i = 0; i < n; i += stride) sample.push_back(static_cast<int>(i));
  // The band of a plane whose points lie on it: within distance_threshold, and not above
  // min_height (objects' feet, from min_height up, keep their own normals).
  auto on = [&options](const Eigen::Vector4d& plane, const Eigen::Vector3f& p) {
    const double h = plane.head<3>().dot(p.cast<double>()) + plane[3];
    return h >= -options.support.distance_threshold &&
           h <= std::min(options.support.distance_threshold, options.support.min_height);
  };
  // Stage 3 on the sample: its normals, RANSAC, then the plane refined on every point. It needs
  // the tree but not the outlier statistics, so it runs as one task beside their grid's.
  PointCloud sample_cloud;
  SupportResult on_sample;
  auto support_on_sample = [&](int threads) {
    model::Stopwatch lap;
    const std::vector<Eigen::Vector3f> sample_normals = neighbours->Normals(
        sample, options.clean.normal_radius, options.clean.normal_k, threads, normal_max_radius);
    for (size_t j = 0; j < sample.size(); ++j) {
      if (sample_normals[j].isZero()) continue;
      sample_cloud.points.push_back(points[sample[j]]);
      sample_cloud.normals.push_back(sample_normals[j]);
    }
    r.clean.seconds_normals = lap.Lap();
    on_sample = FindSupport(sample_cloud, support);
    if (on_sample.found) {
      // The sample's plane refined by least squares on every point near it and not above it (as
      // PCL refines a plane on its inliers): a sample's few thousand inliers leave it off by a
      // fraction of a millimetre, enough to move fits that decide on a threshold.
      const Eigen::Vector4d p0 = on_sample.plane;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      std::vector<int> near;
      for (size_t i = 0; i < n; ++i) {
        if (on(p0, points[i])) {
          near.push_back(static_cast<int>(i));
          mean += points[i].cast<double>();
        }
      }
      if (near.size() >= 3) {
        mean /= static_cast<double>(near.size());
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (int i : near) {
          const Eigen::Vector3d d = points[i].cast<double>() - mean;
          cov += d * d.transpose();
        }
        Eigen::Vector3d normal =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
        if (normal.dot(p0.head<3>()) < 0) normal = -normal;
        on_sample.plane << normal, -normal.dot(mean);
      }
    }
    r.seconds_support = lap.Lap();
  };
  const int mean_k = options.clean.outlier_mean_k;
  double outlier_limit = std::numeric_limits<double>::infinity();
  std::vector<double> mean_distance;  // of every point, when outliers are removed
  if (mean_k > 0 && n > static_cast<size_t>(mean_k)) {
    // pcl::StatisticalOutlierRemoval's limit: mean + stddev_mul · σ of every point's mean
    // distance to its mean_k nearest neighbours (not estimated on the sample: there the limit
    // moves by enough to keep or drop a few edge points, which flips fragile fits).
    std::vector<int> all(n);
    for (size_t i = 0; i < n; ++i) all[i] = static_cast<int>(i);
    mean_distance = neighbours->MeanNeighbourDistances(all, mean_k, options.threads,
                                                       [&] { support_on_sample(1); });
    double sum = 0, sum2 = 0;
    for (double v : mean_distance) sum += v, sum2 += v * v;
    const double m = sum / static_cast<double>(n);
    const double var = n > 1 ? std::max(0.0, (sum2 - sum * m) / (n - 1.0)) : 0.0;
    outlier_limit = m + options.clean.outlier_stddev * std::sqrt(var);
    r.clean.seconds_outliers = watch.Lap();
  } else {
    r.clean.seconds_outliers = watch.Lap();
    support_on_sample(options.threads);
  }
  r.seconds_clean = internal::Since(t0);

  // Off the plane (or everywhere when there is none): outliers out, then normals by PCA; the
  // points on the plane keep their places and take its normal. Points whose neighbourhood gives
  // no normal are dropped, as CleanCloud drops them.
  t0 = std::chrono::steady_clock::now();
  watch.Lap();
  auto on_plane = [&](const Eigen::Vector3f& p) {
    // The plane's normal faces the sensor (d > 0) at every point nearer the plane than d.
    return on_sample.found && on(on_sample.plane, p) &&
           std::abs(on_sample.plane.head<3>().dot(p.cast<double>()) + on_sample.plane[3]) <
               on_sample.plane[3];
  };
  std::vector<int> off;
  for (size_t i = 0; i < n; ++i) {
    if (!on_plane(points[i])) off.push_back(static_cast<int>(i));
  }
  if (std::isfinite(outlier_limit)) {
    std::vector<bool> drop(n, false);
    size_t dropped = 0;
    for (int i : off) {
      if (mean_distance[i] > outlier_limit) drop[i] = true, ++dropped;
    }
    if (dropped > 0) {
      std::vector<Eigen::Vector3f> kept;
      kept.reserve(n - dropped);
      for (size_t i = 0; i < n; ++i) {
        if (!drop[i]) kept.push_back(points[i]);
      }
      points = std::move(kept);
      n = points.size();
      neighbours = std::make_unique<CloudNeighbours>(points);
      spacing = -1;  // of the points before the outliers went
      off.clear();
      for (size_t i = 0; i < n; ++i) {
        if (!on_plane(points[i])) off.push_back(static_cast<int>(i));
      }
    }
  }
  r.clean.after_outliers = n;
  r.clean.seconds_outliers += watch.Lap();
  // Stages 3 and 4 on the points alone (neither the split by the support nor the clustering looks
  // at normals; they only carry them), as one task beside the normals' (whose tree is built on
  // one thread): the normals are put in afterwards, by index. Should a point have no normal (it
  // is then dropped, so the indices move), both stages run again on the final cloud.
  const std::string sampled = up_rule + "; RANSAC on " + std::to_string(sample_cloud.size()) +
                              " of " + std::to_string(n) + " points: " + on_sample.message;
  // A sparse cloud (a laser scan) samples an object with fewer points than a camera's voxel grid
  // does: the noise-cluster bound scales with the area a point stands for (the median spacing,
  // after the outliers are out).
  int min_cluster = options.cluster.min_size;
  if (n > 1) {
    if (spacing < 0) spacing = median_spacing();
    const double d = spacing;
    if (d > 1.5 * dense) {
      min_cluster = std::max(
          10, static_cast<int>(std::lround(options.cluster.min_size * (dense / d) * (dense / d))));
    }
  }
  auto split_and_cluster = [&](const PointCloud& cloud) {
    auto t = std::chrono::steady_clock::now();
    if (on_sample.found) {
      r.support = SplitBySupport(cloud, on_sample.plane, support);
      r.support.message = sampled + "; in all " + r.support.message;
    } else {
      r.support = SupportResult{};
      r.support.above = cloud;
      r.support.above_indices.resize(cloud.size());
      for (size_t i = 0; i < cloud.size(); ++i) r.support.above_indices[i] = static_cast<int>(i);
      r.support.message = sampled;
    }
    r.seconds_support += internal::Since(t);
    t = std::chrono::steady_clock::now();
    ClusterOptions c = options.cluster;
    c.min_size = min_cluster;
    // The border rule needs a scene that fills the image: a table. A lone object (a segment cut
    // from an image, a hand-held view) spans its own bounds.
    if (!c.view_bounds && options.border_rule && r.camera_image && on_sample.found) {
      c.view_bounds = ViewBounds(cloud);
    }
    r.clusters = ClusterObjects(r.support.above, c);
    r.seconds_cluster = internal::Since(t);
  };
  const double support_before = r.seconds_support;
  std::vector<Eigen::Vector3f> estimated;
  {
    PointCloud bare;
    bare.points = points;
    model::ParallelFor(2, options.threads, [&](int task) {
      if (task == 0) {
        estimated = neighbours->Normals(off, options.clean.normal_radius, options.clean.normal_k,
                                        options.threads, normal_max_radius);
        r.clean.seconds_normals += watch.Lap();
      } else {
        split_and_cluster(bare);
      }
    });
  }
  std::vector<Eigen::Vector3f> point_normals(n, on_sample.plane.head<3>().cast<float>());
  for (size_t j = 0; j < off.size(); ++j) point_normals[off[j]] = estimated[j];
  r.cloud.points.reserve(n);
  r.cloud.normals.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    if (point_normals[i].isZero()) {
      ++r.clean.without_normal;
      continue;
    }
    r.cloud.points.push_back(points[i]);
    r.cloud.normals.push_back(point_normals[i]);
  }
  if (r.clean.without_normal > 0) {
    r.seconds_support = support_before;
    split_and_cluster(r.cloud);
  } else {
    auto normals_of = [&](const std::vector<int>& indices, const std::vector<int>* map) {
      std::vector<Eigen::Vector3f> out;
      out.reserve(indices.size());
      for (int k : indices) out.push_back(r.cloud.normals[map ? (*map)[k] : k]);
      return out;
    };
    r.support.above.normals = normals_of(r.support.above_indices, nullptr);
    for (size_t i = 0; i < r.clusters.objects.size(); ++i) {
      r.clusters.objects[i].normals =
          normals_of(r.clusters.object_indices[i], &r.support.above_indices);
    }
    for (size_t i = 0; i < r.clusters.obstacles.size(); ++i) {
      r.clusters.obstacles[i].normals =
          normals_of(r.clusters.obstacle_indices[i], &r.support.above_indices);
    }
  }
  r.seconds_clean += internal::Since(t0);
  r.clean.message += "; off the support plane (" + std::to_string(off.size()) +
                     " points): -> outliers " + std::to_string(r.clean.after_outliers) + " -> " +
                     std::to_string(r.cloud.size()) + " with normals (" +
                     std::to_string(r.clean.without_normal) + " without; the plane's " +
                     std::to_string(n - off.size()) + " inliers take its normal)";
  msg << "clean: " << r.clean.message << "\n";
  msg << "support: " << r.support.message << "\n";
  r.labels.assign(r.cloud.size(), kUnassigned);
  for (int i : r.support.inliers) r.labels[i] = kSupport;
  msg << "objects: " << r.clusters.message << "\n";
  for (size_t i = 0; i < r.clusters.obstacles.size(); ++i) {
    msg << "obstacle " << i + 1 << " (" << r.clusters.obstacles[i].size()
        << " points): " << r.clusters.obstacle_reasons[i] << "\n";
  }
  for (const auto& indices : r.clusters.obstacle_indices) {
    for (int k : indices) r.labels[r.support.above_indices[k]] = kObstacle;
  }
  const std::optional<Eigen::Vector4d> plane =
      r.support.found ? std::optional<Eigen::Vector4d>(r.support.plane) : std::nullopt;

  r.scene.frame = options.frame;
  int unfitted = 0, flat = 0;
  const int clusters = static_cast<int>(r.clusters.objects.size());
  std::vector<Entry> entries(clusters);
  for (int i = 0; i < clusters; ++i) {
    Entry& e = entries[i];
    e.object.cloud = std::move(r.clusters.objects[i]);
    e.indices = std::move(r.clusters.object_indices[i]);
    e.source = "cluster " + std::to_string(i + 1);
    e.plane = plane;
    if (!plane) continue;
    // Too flat to grasp (a sheet on the table, the table's noisy edge): an obstacle.
    std::vector<double> heights;
    for (const auto& p : e.object.cloud.points)
      heights.push_back(plane->head<3>().dot(p.cast<double>()) + (*plane)[3]);
    const size_t k = heights.size() * 95 / 100;
    std::nth_element(heights.begin(), heights.begin() + k, heights.end());
    if (heights[k] < options.min_object_height) e.flat_height = heights[k];
  }
  t0 = std::chrono::steady_clock::now();
  // Objects that stand on others: the object below and those on its top face, each fitted on
  // the plane it stands on.
  if (options.split_stacked && plane) {
    StackOptions stack;
    stack.face_distance = options.fit.distance_threshold;
    stack.min_points = options.cluster.min_size;
    if (options.min_object_height > 0) stack.min_height = options.min_object_height;
    std::vector<std::vector<StackPart>> split(clusters);
    model::ParallelFor(clusters, options.threads, [&](int i) {
      if (entries[i].flat_height < 0)
        split[i] = SplitStacked(entries[i].object.cloud, *plane, stack);
    });
    std::vector<Entry> next;
    for (int i = 0; i < clusters; ++i) {
      if (split[i].size() <= 1) {
        next.push_back(std::move(entries[i]));
        continue;
      }
      for (StackPart& part : split[i]) next.push_back(OfStackPart(entries[i], std::move(part)));
    }
    entries = std::move(next);
    // An object standing on an obstacle that the image border cuts (a can on a box at the edge
    // of the view): the box stays an obstacle, the can, whole in view, is an object.
    for (size_t i = 0; i < r.clusters.obstacles.size() && r.clusters.view_bounds; ++i) {
      if (!r.clusters.obstacle_cut_only[i]) continue;
      Entry whole;
      whole.object.cloud = std::move(r.clusters.obstacles[i]);
      whole.indices = std::move(r.clusters.obstacle_indices[i]);
      whole.source = "obstacle " + std::to_string(i + 1);
      const PointCloud& cloud = whole.object.cloud;
      std::vector<bool> taken(cloud.size(), false);
      for (StackPart& part : SplitStacked(cloud, *plane, stack)) {
        if (part.resting_on < 0 || TouchesViewBorder(cloud, part.indices, *r.clusters.view_bounds,
                                                     options.cluster.border_margin)) {
          continue;
        }
        for (int k : part.indices) taken[k] = true;
        Entry e = OfStackPart(whole, std::move(part));
        e.below = "obstacle " + std::to_string(i + 1) + "'s, cut by the image border";
        entries.push_back(std::move(e));
      }
      std::vector<int>& obstacle = r.clusters.obstacle_indices[i];
      obstacle.clear();  // moved from: what stays an obstacle
      for (size_t k = 0; k < whole.indices.size(); ++k)
        if (!taken[k]) obstacle.push_back(whole.indices[k]);
    }
  }
  // Each entry's primitives, then its mesh, on `threads` threads (each call depends only on its
  // points, so the results do not depend on the thread count).
  // The fit compares normals with its models' over the neighbourhood they were estimated on.
  FitOptions fit = options.fit;
  fit.normal_radius = options.clean.normal_radius;
  fit.normal_k = options.clean.normal_k;
  fit.threads = options.threads;  // each cluster's hypotheses too: three clusters on two threads
  model::ParallelFor(static_cast<int>(entries.size()), options.threads, [&](int i) {
    Entry& e = entries[i];
    if (e.flat_height < 0) e.object.fit = FitPrimitives(e.object.cloud, e.plane, fit);
  });
  // Objects that touch, split at the creases between them, where the pieces' primitives explain
  // their points better than the whole's explain the cluster.
  if (options.split_creases && plane) {
    ConvexSplitOptions convex;
    convex.stand_distance = fit.distance_threshold;
    convex.min_points = options.cluster.min_size;
    if (options.min_object_height > 0) convex.min_height = options.min_object_height;
    std::vector<std::vector<Entry>> pieces(entries.size());
    model::ParallelFor(static_cast<int>(entries.size()), options.threads, [&](int i) {
      const Entry& e = entries[i];
      if (e.flat_height >= 0 || !e.plane) return;
      pieces[i] = SplitAtCreases(e, fit, convex);
    });
    std::vector<Entry> next;
    for (size_t i = 0; i < entries.size(); ++i) {
      if (pieces[i].empty()) {
        next.push_back(std::move(entries[i]));
        continue;
      }
      for (Entry& p : pieces[i]) next.push_back(std::move(p));
    }
    entries = std::move(next);
    // A cluster too large to be one object may be several in a row: those of its standing
    // convex pieces that are small enough and whose primitives explain kOwnShare of their points
    // (the objects of touching scenes: 90% and more) are objects, after the clusters', and the
    // rest stays an obstacle. Not at the image border, where a piece may be larger than it looks
    // (and where the stack split took the clouds of the obstacles the border alone makes), and
    // not for an obstacle that does not reach down to the support (a shelf board, an arm).
    constexpr double kOwnShare = 0.85;
    constexpr double kOnSupport = 0.02;
    const size_t obstacles = r.clusters.obstacles.size();
    std::vector<std::vector<Entry>> found(obstacles);
    model::ParallelFor(static_cast<int>(obstacles), options.threads, [&](int i) {
      if (r.clusters.obstacle_on_border[i] || r.clusters.obstacles[i].empty()) return;
      double lowest = std::numeric_limits<double>::infinity();
      for (const auto& p : r.clusters.obstacles[i].points)
        lowest = std::min(lowest, Height(*plane, p));
      if (lowest > kOnSupport) return;
      Entry whole;
      whole.object.cloud = r.clusters.obstacles[i];
      whole.indices = r.clusters.obstacle_indices[i];
      whole.source = "obstacle " + std::to_string(i + 1);
      whole.plane = plane;
      for (ConvexPart& part : SplitConvex(whole.object.cloud, *plane, convex)) {
        if (static_cast<int>(part.indices.size()) > options.cluster.max_size ||
            ClusterExtent(whole.object.cloud, part.indices) > options.cluster.max_object_extent)
          continue;
        Entry p = PartOf(whole, part.indices);
        p.object.fit = FitPrimitives(p.object.cloud, p.plane, fit);
        if (Explained(p.object.fit) < kOwnShare * p.object.cloud.size()) continue;
        p.object.fit.message =
            whole.source + " (too large to grasp), " + part.message + ": " + p.object.fit.message;
        found[i].push_back(std::move(p));
      }
    });
    for (size_t i = 0; i < obstacles; ++i) {
      if (found[i].empty()) continue;
      std::vector<int>& obstacle = r.clusters.obstacle_indices[i];
      std::vector<int> taken;
      for (Entry& p : found[i]) {
        taken.insert(taken.end(), p.indices.begin(), p.indices.end());
        entries.push_back(std::move(p));
      }
      std::sort(taken.begin(), taken.end());
      std::vector<int> rest;
      std::set_difference(obstacle.begin(), obstacle.end(), taken.begin(), taken.end(),
                          std::back_inserter(rest));
      msg << "obstacle " << i + 1 << ": " << found[i].size() << " objects split off at creases, "
          << rest.size() << " points stay an obstacle\n";
      obstacle = std::move(rest);
    }
  }
  // Objects that touch: one object for each primitive of an entry that stands on its plane,
  // each fitted again on its points.
  if (options.split_touching && plane) {
    SplitOptions split;
    split.stand_distance = fit.distance_threshold;
    split.min_points = options.cluster.min_size;
    split.min_height = options.min_object_height;
    std::vector<Entry> next;
    for (Entry& e : entries) {
      std::vector<SplitObject> parts;
      if (e.flat_height < 0 && !e.object.fit.primitives.empty())
        parts = SplitTouching(e.object.cloud, e.object.fit, e.plane, split);
      if (parts.size() <= 1) {
        next.push_back(std::move(e));
        continue;
      }
      for (SplitObject& part : parts) {
        Entry p = PartOf(e, part.indices);
        p.touching = std::move(part.message);
        next.push_back(std::move(p));
      }
    }
    model::ParallelFor(static_cast<int>(next.size()), options.threads, [&](int k) {
      Entry& e = next[k];
      if (e.touching.empty()) return;
      e.object.fit = FitPrimitives(e.object.cloud, e.plane, fit);
      e.object.fit.message = e.touching + ": " + e.object.fit.message;
    });
    entries = std::move(next);
  }
  r.seconds_fit = internal::Since(t0);
  if (options.build_meshes) {
    t0 = std::chrono::steady_clock::now();
    model::ParallelFor(static_cast<int>(entries.size()), options.threads, [&](int i) {
      FittedObject& o = entries[i].object;
      if (!o.fit.primitives.empty())
        o.mesh = BuildObjectMesh(o.cloud, o.fit.primitives, entries[i].plane, options.mesh);
    });
    r.seconds_mesh = internal::Since(t0);
  }
  r.clusters.object_indices.clear();
  for (Entry& e : entries) {
    FittedObject& o = e.object;
    if (e.flat_height >= 0) {
      ++flat;
      for (int idx : e.indices) r.labels[r.support.above_indices[idx]] = kObstacle;
      msg << e.source << " (" << o.cloud.size() << " points): too flat to grasp ("
          << e.flat_height * 1e3 << " mm high)\n";
    } else if (o.fit.primitives.empty()) {
      ++unfitted;
      msg << e.source << " (" << o.cloud.size() << " points): " << o.fit.message << "\n";
      // its points stay unassigned: they go to the obstacle map
    } else {
      AddObject(options, &e, &r, &msg);
    }
    r.clusters.object_indices.push_back(std::move(e.indices));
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

// FitAtOrigin of `input` moved so that `sensor` is at the origin, its results moved back.
SceneFitResult FitWithSensor(const PointCloud& input, const SceneFitOptions& options,
                             const Eigen::Vector3d& sensor, bool sensor_known) {
  if (sensor.isZero()) return FitAtOrigin(input, options, sensor_known);
  PointCloud moved = input;
  const Eigen::Vector3f s = sensor.cast<float>();
  for (auto& p : moved.points) p -= s;
  SceneFitResult r = FitAtOrigin(moved, options, sensor_known);
  Translate(sensor, &r);
  r.sensor_C = sensor;
  return r;
}

}  // namespace
}  // namespace internal

SceneFitResult FitCloud(const PointCloud& input, const SceneFitOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("SceneFitOptions: " + error);
  const Eigen::Vector3d sensor = options.sensor_C.value_or(Eigen::Vector3d::Zero());
  SceneFitResult r = internal::FitWithSensor(input, options, sensor, options.sensor_C.has_value());
  r.sensor_source = options.sensor_C ? "given" : "origin";
  // A support whose top the sensor could not have seen (the sensor below it): the cloud is in
  // another frame (a robot's base, a world), and the sensor was above the table.
  if (!options.sensor_C && r.support.found &&
      r.support.plane.head<3>().dot(sensor) + r.support.plane[3] < 0) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int i : r.support.inliers) centre += r.cloud.points[i].cast<double>();
    centre /= static_cast<double>(r.support.inliers.size());
    const Eigen::Vector3d estimate =
        centre + options.sensor_estimate_height * r.support.plane.head<3>();
    r = internal::FitWithSensor(input, options, estimate, true);
    r.sensor_source = "estimated";
    r.message = "sensor: estimated at " + internal::Bracketed(estimate) +
                " (the support lies above the sensor at " + internal::Bracketed(sensor) + ")\n" +
                r.message;
  }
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
  if (!o.sensor_C && load.sensor_origin) o.sensor_C = load.sensor_origin;
  SceneFitResult r = FitCloud(load.cloud, o);
  r.scene.source_path = path;
  load.cloud = PointCloud{};
  r.load = std::move(load);
  r.seconds_load = seconds_load;
  if (!options.sensor_C && r.load.sensor_origin) r.sensor_source = "VIEWPOINT";
  r.message = "load: " + r.load.message + "\n" + r.message;
  return r;
}

}  // namespace perception
