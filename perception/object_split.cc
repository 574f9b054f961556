#include "perception/object_split.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "model/signed_distance.h"
#include "perception/planar_hull.h"

namespace perception {
namespace {

// The primitive's smallest extent: a box's thinnest side, a cylinder's or cone's diameter or
// length, a sphere's diameter.
double Thinnest(const model::Shape& shape) {
  if (const auto* b = std::get_if<model::Box>(&shape)) return b->size().minCoeff();
  if (const auto* c = std::get_if<model::Cylinder>(&shape))
    return std::min(2 * c->radius(), c->height());
  if (const auto* c = std::get_if<model::Cone>(&shape))
    return std::min(2 * c->radius(), c->height());
  return 2 * std::get<model::Sphere>(shape).radius();
}

// Two boxes whose axes agree within 10 degrees (in any order): one box the fit cut in two at a
// face it saw badly, not two objects (two aligned boxes side by side look like one to the sensor).
bool AlignedBoxes(const model::Primitive& a, const model::Primitive& b) {
  if (!std::holds_alternative<model::Box>(a.shape) || !std::holds_alternative<model::Box>(b.shape))
    return false;
  const Eigen::Matrix3d dots = (a.X_WP.linear().transpose() * b.X_WP.linear()).cwiseAbs();
  for (int j = 0; j < 3; ++j)
    if (dots.col(j).maxCoeff() < std::cos(10.0 * M_PI / 180.0)) return false;
  return true;
}

}  // namespace

std::vector<SplitObject> SplitTouching(const PointCloud& cluster, const FitResult& fit,
                                       const std::optional<Eigen::Vector4d>& support_plane,
                                       const SplitOptions& options) {
  const size_t primitives = fit.primitives.size();
  // The primitives that stand on the support on their own; the first always counts.
  std::vector<size_t> standing;
  if (primitives > 0) standing.push_back(0);
  if (support_plane && primitives > 1) {
    double floor = std::numeric_limits<double>::infinity();
    for (const auto& p : cluster.points) floor = std::min(floor, Height(*support_plane, p));
    for (size_t k = 1; k < primitives; ++k) {
      const std::vector<int>& in = fit.primitive_inliers[k];
      if (static_cast<int>(in.size()) < options.min_points) continue;
      double low = std::numeric_limits<double>::infinity(), high = -low;
      for (int i : in) {
        const double h = Height(*support_plane, cluster.points[i]);
        low = std::min(low, h);
        high = std::max(high, h);
      }
      const model::Primitive& p = fit.primitives[k];
      // A ball touches the support at one point, below its lowest visible ones.
      bool reaches = low <= floor + options.stand_distance;
      if (const auto* ball = std::get_if<model::Sphere>(&p.shape)) {
        const Eigen::Vector3d& c = p.X_WP.translation();
        const double bottom =
            support_plane->head<3>().dot(c) + (*support_plane)[3] - ball->radius();
        reaches |= std::abs(bottom) <= options.stand_distance;
      }
      if (reaches && high >= options.min_height && Thinnest(p.shape) >= options.min_thickness &&
          p.rms.value_or(0) <= options.max_rms && !AlignedBoxes(fit.primitives[0], p)) {
        standing.push_back(k);
      }
    }
  }
  std::vector<SplitObject> out(std::max<size_t>(standing.size(), 1));
  if (standing.size() <= 1) {
    out[0].indices.resize(cluster.size());
    for (size_t i = 0; i < cluster.size(); ++i) out[0].indices[i] = static_cast<int>(i);
    return out;
  }
  // Each point to the standing primitive nearest it: a handle's points go with the body they
  // hang from, not with the primitive the cluster's fit attached them to.
  for (size_t i = 0; i < cluster.size(); ++i) {
    size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (size_t g = 0; g < standing.size(); ++g) {
      const double d = std::abs(
          model::SignedDistance(fit.primitives[standing[g]], cluster.points[i].cast<double>()));
      if (d < best) {
        best = d;
        nearest = g;
      }
    }
    out[nearest].indices.push_back(static_cast<int>(i));
  }
  for (size_t g = 0; g < standing.size(); ++g) {
    out[g].message = "one of " + std::to_string(standing.size()) +
                     " objects standing side by side in one cluster (its " +
                     fit.primitives[standing[g]].name + " stands on the support on its own)";
  }
  return out;
}

}  // namespace perception
