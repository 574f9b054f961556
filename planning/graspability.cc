#include "planning/graspability.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "planning/friction.h"

namespace planning {
namespace internal {
namespace {

// An upright cone's axis is within this of the support's normal, its base within kOnSupport.
const double kUprightCos = std::cos(20 * M_PI / 180);
constexpr double kOnSupport = 0.01;
// Directions across the normal at which a width is measured.
constexpr int kWidthSteps = 180;

// The primitive's width along unit v_W: its extent both ways.
double Width(const model::Primitive& p, const Eigen::Vector3d& v_W) {
  const Eigen::Vector3d v_P = p.X_WP.linear().transpose() * v_W;
  return SupportExtent(p.shape, v_P) + SupportExtent(p.shape, -v_P);
}

// The narrowest width the fingers could span (see the header).
double NarrowestWidth(const model::Primitive& p, const std::optional<SupportPlane>& support) {
  double narrowest = std::numeric_limits<double>::infinity();
  if (support) {
    const Eigen::Vector3d n = support->nhat_W;
    Eigen::Vector3d x = n.unitOrthogonal();
    const Eigen::Vector3d y = n.cross(x);
    for (int k = 0; k < kWidthSteps; ++k) {  // half a turn: a width is the same both ways
      const double a = M_PI * k / kWidthSteps;
      narrowest = std::min(narrowest, Width(p, std::cos(a) * x + std::sin(a) * y));
    }
    // The primitive's own horizontal axes, exactly (a box's faces need not lie on the grid).
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d h = p.X_WP.linear().col(k) - p.X_WP.linear().col(k).dot(n) * n;
      if (h.norm() > 1e-6) narrowest = std::min(narrowest, Width(p, h.normalized()));
    }
    return narrowest;
  }
  for (int k = 0; k < 3; ++k) narrowest = std::min(narrowest, Width(p, p.X_WP.linear().col(k)));
  return narrowest;
}

std::string Metres(double v) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << v << " m";
  return os.str();
}

std::string Degrees(double rad) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << rad * 180 / M_PI << "°";
  return os.str();
}

// Why `p` cannot be held, or empty.
std::string Unholdable(const model::Primitive& p, double span, double mu,
                       const std::optional<SupportPlane>& support) {
  const auto* cone = std::get_if<model::Cone>(&p.shape);
  const double half_angle = cone ? std::atan2(cone->radius(), cone->height()) : 0;
  // A cone no steeper than the friction cone can be pinched across its side at any section,
  // down to the apex: the contacts' push along the axis is within friction. Its base's width
  // does not bound what the hand must span.
  const bool within_friction = cone && half_angle <= std::atan(mu);
  if (!within_friction) {
    const double width = NarrowestWidth(p, support);
    if (width > span) {
      return "narrowest width " + Metres(width) + " exceeds the hand's span " + Metres(span);
    }
  }
  if (!cone || !support || within_friction) return "";
  const Eigen::Vector3d n = support->nhat_W;
  const Eigen::Vector3d a = p.X_WP.linear().col(2);
  const double base = (p.X_WP.translation() - support->p_W).dot(n) -
                      SupportExtent(p.shape, p.X_WP.linear().transpose() * -n);
  if (a.dot(n) >= kUprightCos && base <= kOnSupport) {
    std::ostringstream os;
    os << "a cone standing on its base, half-angle " << Degrees(half_angle)
       << " steeper than the friction cone (atan " << std::setprecision(3) << mu << " = "
       << Degrees(std::atan(mu)) << "): no contact on its side can lift it";
    return os.str();
  }
  return "";
}

}  // namespace
}  // namespace internal

double HandSpan(const hand::HandModel& hand) {
  double span = 0;
  for (const auto& [name, dofs] : hand.preshapes()) {
    const auto tips = hand::FingertipPoints(hand, hand::StateFromDofs(hand, dofs));
    for (size_t i = 0; i < tips.size(); ++i) {
      for (size_t j = i + 1; j < tips.size(); ++j) {
        span = std::max(span, std::abs(tips[i].x() - tips[j].x()));
      }
    }
  }
  return span;
}

double JawGrip(const hand::HandModel& hand) {
  if (!hand.parallel_jaw()) return std::numeric_limits<double>::infinity();
  double grip = 0;
  for (const auto& finger : hand.fingers()) {
    const double effort = hand.joints()[finger.proximal_joint].effort;
    if (!(effort > 0)) return std::numeric_limits<double>::infinity();
    grip += effort;
  }
  return grip;
}

double MostFriction(const hand::HandModel& hand, const std::string& object_material) {
  double mu = 0;
  for (const auto& link : hand.links()) {
    if (link.can_contact) mu = std::max(mu, FrictionCoefficient(link.material, object_material));
  }
  return mu;
}

Graspability AssessGraspability(const std::vector<model::Primitive>& primitives, double span,
                                double mu, const std::optional<SupportPlane>& support) {
  if (primitives.empty()) throw std::invalid_argument("AssessGraspability: no primitives");
  if (!(span > 0) || !std::isfinite(span)) {
    throw std::invalid_argument("AssessGraspability: span must be finite and > 0; got " +
                                std::to_string(span));
  }
  if (!(mu >= 0) || !std::isfinite(mu)) {
    throw std::invalid_argument("AssessGraspability: mu must be finite and >= 0; got " +
                                std::to_string(mu));
  }
  Graspability g;
  std::string reasons;
  for (const auto& p : primitives) {
    const std::string why = internal::Unholdable(p, span, mu, support);
    if (why.empty()) return g;
    reasons += (reasons.empty() ? "" : "; ") + (primitives.size() > 1 ? p.name + ": " + why : why);
  }
  g.graspable = false;
  g.reason = reasons;
  return g;
}

}  // namespace planning
