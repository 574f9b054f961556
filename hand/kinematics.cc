// Forward kinematics of a HandModel: joint values from DOFs, link poses,
// fingertips, posed mesh.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "hand/hand_model.h"

namespace hand {
namespace internal {
namespace {

double Clamp(const Joint& j, double q) {
  if (j.type == Joint::Type::kFixed) return 0;
  return std::min(j.upper, std::max(j.lower, q));
}

void CheckState(const HandModel& hand, const HandState& state,
                const char* who) {
  if (state.q.size() != static_cast<int>(hand.joints().size())) {
    throw std::invalid_argument(
        std::string(who) + ": the state has " + std::to_string(state.q.size()) +
        " joint values; hand '" + hand.name() + "' has " +
        std::to_string(hand.joints().size()) + " joints");
  }
  if (!state.q.allFinite()) {
    throw std::invalid_argument(std::string(who) +
                                ": joint values must be finite; got " +
                                state.ToString());
  }
}

}  // namespace
}  // namespace internal

std::string HandState::ToString() const {
  std::ostringstream s;
  s.precision(17);
  s << "q=[";
  for (int i = 0; i < q.size(); ++i) s << (i ? ", " : "") << q[i];
  s << "]";
  return s.str();
}

HandState StateFromDofs(const HandModel& hand, const Eigen::VectorXd& dofs) {
  const auto& D = hand.dofs();
  const auto& J = hand.joints();
  if (dofs.size() != static_cast<int>(D.size())) {
    std::string names;
    for (const auto& d : D) names += (names.empty() ? "" : ", ") + d.name;
    throw std::invalid_argument("StateFromDofs: hand '" + hand.name() +
                                "' has " + std::to_string(D.size()) +
                                " DOFs (" + names + "); got " +
                                std::to_string(dofs.size()) + " values");
  }
  for (int d = 0; d < dofs.size(); ++d) {
    if (!std::isfinite(dofs[d])) {
      throw std::invalid_argument("StateFromDofs: DOF '" + D[d].name +
                                  "' must be finite; got " +
                                  std::to_string(dofs[d]));
    }
  }
  const int n = static_cast<int>(J.size());
  HandState state;
  state.q = Eigen::VectorXd::Zero(n);
  std::vector<bool> known(n, false);
  for (size_t d = 0; d < D.size(); ++d) {
    state.q[D[d].joint] = std::min(D[d].upper, std::max(D[d].lower, dofs[d]));
    known[D[d].joint] = true;
  }
  // Mimic chains were checked for cycles at load, so this recursion ends.
  std::function<double(int)> value = [&](int j) -> double {
    if (known[j]) return state.q[j];
    known[j] = true;
    if (J[j].mimic_of >= 0) {
      state.q[j] = internal::Clamp(
          J[j], J[j].multiplier * value(J[j].mimic_of) + J[j].offset);
    }
    return state.q[j];
  };
  for (int j = 0; j < n; ++j) value(j);
  return state;
}

std::vector<Eigen::Isometry3d> LinkPoses(const HandModel& hand,
                                         const HandState& state) {
  internal::CheckState(hand, state, "LinkPoses");
  const auto& J = hand.joints();
  std::vector<Eigen::Isometry3d> X_HL(hand.links().size(),
                                      Eigen::Isometry3d::Identity());
  X_HL[0] = hand.X_RH().inverse();
  // joints() is in depth-first order: each joint's parent link is posed before
  // its child.
  for (size_t j = 0; j < J.size(); ++j) {
    X_HL[J[j].child_link] =
        X_HL[J[j].parent_link] *
        JointTransform(J[j], state.q[static_cast<int>(j)]);
  }
  return X_HL;
}

Eigen::Isometry3d JointTransform(const Joint& joint, double q) {
  Eigen::Isometry3d X_PC = joint.X_PJ;
  if (joint.type == Joint::Type::kRevolute)
    X_PC.rotate(Eigen::AngleAxisd(internal::Clamp(joint, q), joint.axis_J));
  if (joint.type == Joint::Type::kPrismatic)
    X_PC.translate(internal::Clamp(joint, q) * joint.axis_J);
  return X_PC;
}

std::vector<Eigen::Vector3d> FingertipPoints(const HandModel& hand,
                                             const HandState& state) {
  const auto X_HL = LinkPoses(hand, state);
  std::vector<Eigen::Vector3d> p_HT;
  for (const auto& f : hand.fingers())
    p_HT.push_back(X_HL[f.tip_link] * f.p_LT);
  return p_HT;
}

Eigen::VectorXd JawOpeningDofs(const HandModel& hand, const Eigen::VectorXd& preshape,
                               double opening) {
  if (!(opening > 0) || !hand.parallel_jaw()) return preshape;
  Eigen::VectorXd lower(preshape.size()), upper(preshape.size());
  for (int d = 0; d < preshape.size(); ++d) {
    lower[d] = hand.dofs()[d].lower;
    upper[d] = hand.dofs()[d].upper;
  }
  auto width = [&](const Eigen::VectorXd& v) {
    const auto tips = FingertipPoints(hand, StateFromDofs(hand, v));
    double lo = tips[0].x(), hi = tips[0].x();
    for (const auto& t : tips) lo = std::min(lo, t.x()), hi = std::max(hi, t.x());
    return hi - lo;
  };
  const double w0 = width(lower), w1 = width(upper);
  if (!(w1 > w0)) return preshape;
  const double t = std::clamp((opening - w0) / (w1 - w0), 0.0, 1.0);
  return lower + t * (upper - lower);
}

model::TriangleMesh PosedHandMesh(const HandModel& hand,
                                  const HandState& state) {
  const auto X_HL = LinkPoses(hand, state);
  const auto& links = hand.links();
  const auto& J = hand.joints();
  // Each subtree of the root gets a hue; depth in the tree sets the shade.
  static constexpr std::array<std::array<double, 3>, 6> kHues{{{205, 75, 65},
                                                               {70, 160, 85},
                                                               {65, 110, 205},
                                                               {215, 165, 50},
                                                               {150, 85, 185},
                                                               {60, 175, 175}}};
  std::vector<int> branch(links.size(), -1), depth(links.size(), 0);
  int branches = 0;
  for (size_t l = 1; l < links.size(); ++l) {
    const int parent = J[links[l].parent_joint].parent_link;
    depth[l] = depth[parent] + 1;
    branch[l] = parent == 0 ? branches++ : branch[parent];
  }
  model::TriangleMesh mesh;
  for (size_t l = 0; l < links.size(); ++l) {
    model::TriangleMesh part = links[l].collision_L.Transformed(X_HL[l]);
    std::array<std::uint8_t, 3> color{165, 165, 170};
    if (branch[l] >= 0) {
      const auto& hue = kHues[branch[l] % kHues.size()];
      const double shade = std::min(1.25, 0.55 + 0.25 * (depth[l] - 1));
      for (int c = 0; c < 3; ++c) {
        color[c] = static_cast<std::uint8_t>(
            std::min(255.0, std::round(hue[c] * shade)));
      }
    }
    part.Paint(color);
    mesh.Append(part);
  }
  return mesh;
}

}  // namespace hand
