// `primgrasp arm`: loads an arm, prints its DH rows and limits; with --q the flange and link poses
// (forward kinematics), with --pose every inverse-kinematics solution.

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.h"
#include "arm/arm_model.h"
#include "model/pose.h"

namespace app {
namespace internal {
namespace {

struct ArmOptions {
  std::string arm_dir;       // empty: the bundled Puma 560
  std::vector<double> q;     // 6 joint values (rad), or empty
  std::vector<double> pose;  // x y z qx qy qz qw of F in B, or empty
  bool json = false;

  bool IsValid(std::string* error) const {
    for (double v : q) {
      if (!std::isfinite(v)) {
        *error = "--q: every value must be finite";
        return false;
      }
    }
    for (double v : pose) {
      if (!std::isfinite(v)) {
        *error = "--pose: every value must be finite";
        return false;
      }
    }
    return true;
  }
};

std::string Num(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << (std::abs(v) < 0.5e-12 ? 0.0 : v);
  return s.str();
}

nlohmann::ordered_json PoseJson(const Eigen::Isometry3d& X) {
  const auto q = model::QuaternionXyzw(X.linear());
  const Eigen::Vector3d p = X.translation();
  return {{"position", {p.x(), p.y(), p.z()}}, {"orientation", {q[0], q[1], q[2], q[3]}}};
}

std::string PoseText(const Eigen::Isometry3d& X) {
  const auto q = model::QuaternionXyzw(X.linear());
  const Eigen::Vector3d p = X.translation();
  return "p=[" + Num(p.x(), 6) + ", " + Num(p.y(), 6) + ", " + Num(p.z(), 6) + "] q=[" +
         Num(q[0], 6) + ", " + Num(q[1], 6) + ", " + Num(q[2], 6) + ", " + Num(q[3], 6) + "]";
}

std::string JointsText(const arm::JointVector& q) {
  std::string s;
  for (int i = 0; i < q.size(); ++i) s += (i ? " " : "") + Num(q[i], 6);
  return s;
}

int RunArm(const ArmOptions& o) {
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("arm: " + error);
  const arm::ArmModel a = arm::ArmModel::Load(o.arm_dir.empty() ? arm::BundledArmDir() : o.arm_dir);
  std::optional<arm::JointVector> q;
  if (!o.q.empty()) q = Eigen::Map<const arm::JointVector>(o.q.data());
  std::optional<Eigen::Isometry3d> X_BF;
  if (!o.pose.empty()) {
    X_BF = model::MakePose(Eigen::Vector3d(o.pose[0], o.pose[1], o.pose[2]),
                           {o.pose[3], o.pose[4], o.pose[5], o.pose[6]});
  }
  std::vector<arm::JointVector> solutions;
  std::optional<size_t> nearest;
  if (X_BF) {
    solutions = a.InverseKinematics(*X_BF);
    if (q) nearest = arm::NearestSolution(solutions, *q);
  }

  if (o.json) {
    nlohmann::ordered_json j;
    j["arm"] = a.name();
    j["dir"] = a.dir();
    j["units"] = "SI (m, rad); quaternions [x, y, z, w]; poses in the base frame B";
    auto& jj = j["joints"] = nlohmann::ordered_json::array();
    for (const auto& jt : a.joints()) {
      jj.push_back({{"name", jt.name},
                    {"d", jt.d},
                    {"a", jt.a},
                    {"alpha", jt.alpha},
                    {"theta_offset", jt.theta_offset},
                    {"lower", jt.lower},
                    {"upper", jt.upper}});
    }
    if (q) {
      j["q"] = std::vector<double>(q->data(), q->data() + 6);
      j["within_limits"] = a.WithinLimits(*q);
      j["flange"] = PoseJson(a.ForwardKinematics(*q));
      auto& jl = j["links"] = nlohmann::ordered_json::array();
      const auto X_BL = a.LinkPoses(*q);
      for (size_t l = 0; l < a.links().size(); ++l) {
        nlohmann::ordered_json e = PoseJson(X_BL[l]);
        e["name"] = a.links()[l].name;
        jl.push_back(e);
      }
    }
    if (X_BF) {
      auto& js = j["solutions"] = nlohmann::ordered_json::array();
      for (size_t s = 0; s < solutions.size(); ++s) {
        nlohmann::ordered_json e = {
            {"q", std::vector<double>(solutions[s].data(), solutions[s].data() + 6)},
            {"within_limits", a.WithinLimits(solutions[s])}};
        if (nearest) e["nearest"] = s == *nearest;
        js.push_back(e);
      }
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  }

  std::ostream& out = std::cout;
  out << "arm " << a.name() << " (" << a.dir() << ")\n"
      << "standard DH: A_i = Rz(q_i + offset) Tz(d) Tx(a) Rx(alpha); frame B at the base, F the "
         "flange; SI units\n\n"
      << "  " << std::left << std::setw(10) << "joint" << std::right << std::setw(9) << "d"
      << std::setw(9) << "a" << std::setw(9) << "alpha" << std::setw(9) << "offset" << std::setw(10)
      << "lower" << std::setw(9) << "upper" << std::setw(16) << "(deg)\n";
  for (const auto& jt : a.joints()) {
    out << "  " << std::left << std::setw(10) << jt.name << std::right << std::setw(9)
        << Num(jt.d, 5) << std::setw(9) << Num(jt.a, 5) << std::setw(9) << Num(jt.alpha, 4)
        << std::setw(9) << Num(jt.theta_offset, 4) << std::setw(10) << Num(jt.lower, 4)
        << std::setw(9) << Num(jt.upper, 4) << "   " << Num(jt.lower * 180 / M_PI, 0) << " .. "
        << Num(jt.upper * 180 / M_PI, 0) << "\n";
  }
  out << "\nlinks:";
  for (const auto& l : a.links()) out << " " << l.name << " (" << l.pieces_L.size() << ")";
  out << "\n";
  if (q) {
    out << "\nq = " << JointsText(*q) << (a.WithinLimits(*q) ? "" : "  (outside the limits)")
        << "\nflange X_BF: " << PoseText(a.ForwardKinematics(*q)) << "\n";
  }
  if (X_BF) {
    out << "\nIK of X_BF " << PoseText(*X_BF) << ": ";
    if (solutions.empty()) {
      out << "unreachable (no solution)\n";
    } else {
      out << solutions.size() << " solutions (rad)\n";
      for (size_t s = 0; s < solutions.size(); ++s) {
        out << "  " << JointsText(solutions[s])
            << (a.WithinLimits(solutions[s]) ? "  within limits" : "  outside the limits")
            << (nearest && *nearest == s ? "  <- nearest --q" : "") << "\n";
      }
    }
  }
  return 0;
}

}  // namespace
}  // namespace internal

void AddArmCommand(CLI::App& app, Runner* runner) {
  auto o = std::make_shared<internal::ArmOptions>();
  auto* sub = app.add_subcommand(
      "arm",
      "Load an arm; print its DH rows and limits, its forward kinematics at --q and every "
      "inverse-kinematics solution for --pose.");
  sub->add_option("--arm", o->arm_dir, "Arm folder with arm.yaml (default: the bundled Puma 560)");
  sub->add_option("--q", o->q, "Six joint values (rad): print the flange pose X_BF")->expected(6);
  sub->add_option("--pose", o->pose,
                  "Flange pose in B: x y z qx qy qz qw (m; quaternion [x, y, z, w]): print every "
                  "IK solution (with --q, the one nearest it is marked)")
      ->expected(7);
  sub->add_flag("--json", o->json, "Print JSON: joints, and the FK / IK results");
  sub->callback([runner, o] { *runner = [o]() { return internal::RunArm(*o); }; });
}

}  // namespace app
