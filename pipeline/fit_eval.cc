#include "pipeline/fit_eval.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <variant>

namespace pipeline {
namespace internal {
namespace {

constexpr double kNaN = TruePrimitiveOutcome::kNaN;
constexpr double kPi = 3.14159265358979323846;
const char* const kTypes[] = {"sphere", "cylinder", "cone", "box"};

// The angle between two directions (accurate near 0 and pi).
double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The 24 rotations that map the coordinate axes onto themselves (signed permutations, det +1).
const std::vector<Eigen::Matrix3d>& AxisRotations() {
  static const std::vector<Eigen::Matrix3d> rotations = [] {
    std::vector<Eigen::Matrix3d> out;
    int perm[3] = {0, 1, 2};
    do {
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        for (int j = 0; j < 3; ++j) S(perm[j], j) = (signs >> j) & 1 ? -1.0 : 1.0;
        if (S.determinant() > 0) out.push_back(S);
      }
    } while (std::next_permutation(perm, perm + 3));
    return out;
  }();
  return rotations;
}

// For boxes: the axis rotation S (fitted frame turned to R_f S) nearest the true frame, and its
// angle.
std::pair<Eigen::Matrix3d, double> BestBoxAlignment(const model::Primitive& truth,
                                                    const model::Primitive& fitted) {
  const Eigen::Matrix3d R = truth.X_WP.rotation().transpose() * fitted.X_WP.rotation();
  Eigen::Matrix3d best = Eigen::Matrix3d::Identity();
  double best_angle = std::numeric_limits<double>::infinity();
  for (const Eigen::Matrix3d& S : AxisRotations()) {
    const double angle = Eigen::AngleAxisd(Eigen::Matrix3d(R * S)).angle();
    if (angle < best_angle - 1e-12) {
      best_angle = angle;
      best = S;
    }
  }
  return {best, best_angle};
}

double Relative(double fitted, double truth) { return std::abs(fitted - truth) / truth; }

bool SameType(const model::Primitive& a, const model::Primitive& b) {
  return a.shape.index() == b.shape.index();
}

// Pairs (i, j) with cost(i, j) <= max_cost, nearest first (ties: lower i, then lower j), each i
// and each j used once.
template <typename Cost>
std::vector<std::pair<int, int>> GreedyMatch(int n, int m, double max_cost, const Cost& cost) {
  std::vector<std::tuple<double, int, int>> pairs;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double c = cost(i, j);
      if (std::isfinite(c) && c <= max_cost) pairs.emplace_back(c, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> used_i(n, false), used_j(m, false);
  std::vector<std::pair<int, int>> out;
  for (const auto& [c, i, j] : pairs) {
    if (used_i[i] || used_j[j]) continue;
    used_i[i] = used_j[j] = true;
    out.emplace_back(i, j);
  }
  return out;
}

double Ratio(int num, int den) { return den > 0 ? static_cast<double>(num) / den : kNaN; }

std::string Percent(double ratio) {
  if (std::isnan(ratio)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * ratio << "%";
  return s.str();
}

// "3.1 mm", or "-" for NaN.
std::string Number(double v, const char* unit) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << v << unit;
  return s.str();
}

std::string Pair(const Quantiles& q, int precision) {
  if (q.count == 0) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << q.median << " / " << q.p90;
  return s.str();
}

}  // namespace
}  // namespace internal

bool MatchOptions::IsValid(std::string* error) const {
  auto bad = [&](const char* field, double v) {
    if (error) {
      std::ostringstream s;
      s << field << ": must be finite and > 0; got " << v;
      *error = s.str();
    }
    return false;
  };
  if (!(std::isfinite(max_object_distance) && max_object_distance > 0))
    return bad("max_object_distance", max_object_distance);
  if (!(std::isfinite(max_primitive_distance) && max_primitive_distance > 0))
    return bad("max_primitive_distance", max_primitive_distance);
  return true;
}

double CenterError(const model::Primitive& truth, const model::Primitive& fitted) {
  return (truth.X_WP.translation() - fitted.X_WP.translation()).norm();
}

double AxisError(const model::Primitive& truth, const model::Primitive& fitted) {
  if (!internal::SameType(truth, fitted)) return internal::kNaN;
  const Eigen::Vector3d a = truth.X_WP.rotation().col(2), b = fitted.X_WP.rotation().col(2);
  if (std::holds_alternative<model::Cylinder>(truth.shape)) {
    const double angle = internal::Angle(a, b);
    return std::min(angle, internal::kPi - angle);
  }
  if (std::holds_alternative<model::Cone>(truth.shape)) return internal::Angle(a, b);
  if (std::holds_alternative<model::Box>(truth.shape))
    return internal::BestBoxAlignment(truth, fitted).second;
  return internal::kNaN;  // sphere
}

double SizeError(const model::Primitive& truth, const model::Primitive& fitted) {
  if (!internal::SameType(truth, fitted)) return internal::kNaN;
  using internal::Relative;
  if (const auto* t = std::get_if<model::Sphere>(&truth.shape))
    return Relative(std::get<model::Sphere>(fitted.shape).radius(), t->radius());
  if (const auto* t = std::get_if<model::Cylinder>(&truth.shape))
    return Relative(std::get<model::Cylinder>(fitted.shape).radius(), t->radius());
  if (const auto* t = std::get_if<model::Cone>(&truth.shape))
    return Relative(std::get<model::Cone>(fitted.shape).radius(), t->radius());
  const auto& t = std::get<model::Box>(truth.shape);
  const Eigen::Matrix3d S = internal::BestBoxAlignment(truth, fitted).first;
  // The fitted box described along R_f S has side j = fitted side k where S(k, j) = ±1.
  const Eigen::Vector3d size_f =
      S.cwiseAbs().transpose() * std::get<model::Box>(fitted.shape).size();
  double worst = 0;
  for (int j = 0; j < 3; ++j) worst = std::max(worst, Relative(size_f[j], t.size()[j]));
  return worst;
}

double HeightError(const model::Primitive& truth, const model::Primitive& fitted) {
  if (!internal::SameType(truth, fitted)) return internal::kNaN;
  if (const auto* t = std::get_if<model::Cylinder>(&truth.shape))
    return internal::Relative(std::get<model::Cylinder>(fitted.shape).height(), t->height());
  if (const auto* t = std::get_if<model::Cone>(&truth.shape))
    return internal::Relative(std::get<model::Cone>(fitted.shape).height(), t->height());
  return internal::kNaN;
}

SceneEvaluation EvaluateFit(const model::Scene& truth, const model::Scene& fitted,
                            const MatchOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("EvaluateFit: options." + error);
  SceneEvaluation e;
  e.true_objects = static_cast<int>(truth.objects.size());
  e.fitted_objects = static_cast<int>(fitted.objects.size());
  // Objects without primitives have no centroid; they match nothing.
  auto centroid = [](const model::SceneObject& o) -> std::optional<Eigen::Vector3d> {
    if (o.primitives.empty()) return std::nullopt;
    return model::VolumeCentroid(o);
  };
  std::vector<std::optional<Eigen::Vector3d>> c_true, c_fit;
  for (const auto& o : truth.objects) c_true.push_back(centroid(o));
  for (const auto& o : fitted.objects) c_fit.push_back(centroid(o));
  e.object_matches = internal::GreedyMatch(
      e.true_objects, e.fitted_objects, options.max_object_distance, [&](int i, int j) {
        return c_true[i] && c_fit[j] ? (*c_true[i] - *c_fit[j]).norm() : internal::kNaN;
      });

  // Outcomes in scene order; first[i] is the index of object i's first primitive.
  std::vector<int> first_true, first_fit;
  for (const auto& o : truth.objects) {
    first_true.push_back(static_cast<int>(e.truth.size()));
    for (size_t k = 0; k < o.primitives.size(); ++k) {
      TruePrimitiveOutcome t;
      t.object = o.name;
      t.primitive = o.primitives[k].name;
      t.type = model::TypeName(o.primitives[k].shape);
      t.main = k == 0;
      e.truth.push_back(t);
    }
  }
  for (const auto& o : fitted.objects) {
    first_fit.push_back(static_cast<int>(e.fitted.size()));
    for (const auto& p : o.primitives)
      e.fitted.push_back({o.name, p.name, model::TypeName(p.shape), false});
  }

  for (const auto& [i, j] : e.object_matches) {
    const auto& pt = truth.objects[i].primitives;
    const auto& pf = fitted.objects[j].primitives;
    for (size_t k = 0; k < pt.size(); ++k) e.truth[first_true[i] + k].object_found = true;
    auto pairs = internal::GreedyMatch(static_cast<int>(pt.size()), static_cast<int>(pf.size()),
                                       options.max_primitive_distance,
                                       [&](int a, int b) { return CenterError(pt[a], pf[b]); });
    const bool main_true_free =
        std::none_of(pairs.begin(), pairs.end(), [](const auto& p) { return p.first == 0; });
    const bool main_fit_free =
        std::none_of(pairs.begin(), pairs.end(), [](const auto& p) { return p.second == 0; });
    if (!pt.empty() && !pf.empty() && main_true_free && main_fit_free) pairs.emplace_back(0, 0);
    for (const auto& [a, b] : pairs) {
      TruePrimitiveOutcome& t = e.truth[first_true[i] + a];
      FittedPrimitiveOutcome& f = e.fitted[first_fit[j] + b];
      f.matched = true;
      t.found = true;
      t.fitted_object = f.object;
      t.fitted_primitive = f.primitive;
      t.fitted_type = f.type;
      t.center_error = CenterError(pt[a], pf[b]);
      t.axis_error = AxisError(pt[a], pf[b]);
      t.size_error = SizeError(pt[a], pf[b]);
      t.height_error = HeightError(pt[a], pf[b]);
    }
  }
  return e;
}

Quantiles ComputeQuantiles(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  Quantiles q;
  q.count = static_cast<int>(values.size());
  if (values.empty()) return q;
  std::sort(values.begin(), values.end());
  auto at = [&](double p) {
    const double x = p * (values.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(x));
    const size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (x - lo) * (values[hi] - values[lo]);
  };
  q.median = at(0.5);
  q.p90 = at(0.9);
  return q;
}

double TypeSummary::Recall() const { return internal::Ratio(found, true_count); }
double TypeSummary::Precision() const { return internal::Ratio(fitted_matched, fitted_count); }
double TypeSummary::TypeAccuracy() const { return internal::Ratio(type_correct, found); }

EvalSummary Summarize(const std::vector<SceneEvaluation>& scenes) {
  EvalSummary s;
  s.scenes = static_cast<int>(scenes.size());
  s.objects.type = "objects";
  for (const char* type : internal::kTypes) {
    TypeSummary t;
    t.type = type;
    std::vector<double> center, axis, size, height;
    for (const auto& e : scenes) {
      for (const auto& p : e.truth) {
        if (p.type != type) continue;
        ++t.true_count;
        if (!p.found) continue;
        ++t.found;
        if (p.fitted_type == p.type) ++t.type_correct;
        center.push_back(p.center_error * 1e3);
        axis.push_back(p.axis_error * 180.0 / internal::kPi);
        size.push_back(p.size_error * 100.0);
        height.push_back(p.height_error * 100.0);
      }
      for (const auto& f : e.fitted) {
        if (f.type != type) continue;
        ++t.fitted_count;
        if (f.matched) ++t.fitted_matched;
      }
    }
    t.center_mm = ComputeQuantiles(center);
    t.axis_deg = ComputeQuantiles(axis);
    t.size_percent = ComputeQuantiles(size);
    t.height_percent = ComputeQuantiles(height);

    TargetCheck c;
    c.type = type;
    c.has_data = t.found > 0;
    c.type_ok = c.has_data && t.TypeAccuracy() >= 0.95;
    c.center_ok = t.center_mm.count > 0 && t.center_mm.median <= 5.0;
    c.axis_ok = t.type == "sphere" || (t.axis_deg.count > 0 && t.axis_deg.median <= 3.0);
    c.size_ok = t.size_percent.count > 0 && t.size_percent.median <= 5.0;
    s.targets.push_back(c);
    s.types.push_back(t);
  }
  for (const auto& e : scenes) {
    s.objects.true_count += e.true_objects;
    s.objects.found += static_cast<int>(e.object_matches.size());
    s.objects.fitted_count += e.fitted_objects;
    s.objects.fitted_matched += static_cast<int>(e.object_matches.size());
  }
  return s;
}

std::vector<KindSummary> SummarizeKinds(const std::vector<SceneEvaluation>& scenes,
                                        const std::vector<std::vector<std::string>>& kinds) {
  if (kinds.size() != scenes.size())
    throw std::invalid_argument("SummarizeKinds: " + std::to_string(kinds.size()) +
                                " kind lists for " + std::to_string(scenes.size()) + " scenes");
  std::map<std::string, KindSummary> by_kind;
  std::map<std::string, std::vector<double>> centers;
  for (size_t s = 0; s < scenes.size(); ++s) {
    size_t k = 0;
    for (const auto& p : scenes[s].truth) {
      if (!p.main) continue;
      if (k >= kinds[s].size())
        throw std::invalid_argument("SummarizeKinds: scene " + std::to_string(s) + " has more " +
                                    "objects than its " + std::to_string(kinds[s].size()) +
                                    " kinds");
      KindSummary& ks = by_kind[kinds[s][k]];
      ks.kind = kinds[s][k++];
      ++ks.objects;
      if (!p.object_found) continue;
      ++ks.found;
      if (p.found && p.fitted_type == p.type) ++ks.main_type_correct;
      if (p.found) centers[ks.kind].push_back(p.center_error * 1e3);
    }
    if (k != kinds[s].size())
      throw std::invalid_argument("SummarizeKinds: scene " + std::to_string(s) + " has " +
                                  std::to_string(k) + " objects but " +
                                  std::to_string(kinds[s].size()) + " kinds");
  }
  std::vector<KindSummary> out;
  for (auto& [kind, ks] : by_kind) {
    ks.center_mm = ComputeQuantiles(centers[kind]);
    out.push_back(ks);
  }
  return out;
}

std::string FormatKinds(const std::vector<KindSummary>& kinds) {
  std::ostringstream out;
  out << std::left << std::setw(16) << "kind" << std::right << std::setw(8) << "objects"
      << std::setw(8) << "found" << std::setw(12) << "main type" << std::setw(20)
      << "main centre (mm)"
      << "\n";
  for (const auto& k : kinds) {
    out << std::left << std::setw(16) << k.kind << std::right << std::setw(8) << k.objects
        << std::setw(8) << internal::Percent(internal::Ratio(k.found, k.objects)) << std::setw(12)
        << internal::Percent(internal::Ratio(k.main_type_correct, k.found)) << std::setw(20)
        << internal::Pair(k.center_mm, 1) << "\n";
  }
  return out.str();
}

std::string FormatSummary(const EvalSummary& s) {
  using internal::Number;
  using internal::Pair;
  using internal::Percent;
  std::ostringstream out;
  out << s.scenes << " scenes; errors as median / 90th percentile over the matched primitives\n";
  out << std::left << std::setw(10) << "type" << std::right << std::setw(6) << "true"
      << std::setw(8) << "recall" << std::setw(8) << "fitted" << std::setw(8) << "prec."
      << std::setw(9) << "type ok" << std::setw(16) << "centre (mm)" << std::setw(15)
      << "axis (deg)" << std::setw(16) << "radius/size %" << std::setw(15) << "height %"
      << "\n";
  auto row = [&](const TypeSummary& t) {
    out << std::left << std::setw(10) << t.type << std::right << std::setw(6) << t.true_count
        << std::setw(8) << Percent(t.Recall()) << std::setw(8) << t.fitted_count << std::setw(8)
        << Percent(t.Precision()) << std::setw(9) << Percent(t.TypeAccuracy()) << std::setw(16)
        << Pair(t.center_mm, 1) << std::setw(15) << Pair(t.axis_deg, 1) << std::setw(16)
        << Pair(t.size_percent, 1) << std::setw(15) << Pair(t.height_percent, 1) << "\n";
  };
  for (const auto& t : s.types) row(t);
  const TypeSummary& o = s.objects;
  out << std::left << std::setw(10) << "objects" << std::right << std::setw(6) << o.true_count
      << std::setw(8) << Percent(o.Recall()) << std::setw(8) << o.fitted_count << std::setw(8)
      << Percent(o.Precision()) << "\n";
  out << "targets (type >= 95%, centre <= 5 mm, axis <= 3 deg, radius/size <= 5%, medians):\n";
  for (size_t k = 0; k < s.targets.size(); ++k) {
    const TargetCheck& c = s.targets[k];
    const TypeSummary& t = s.types[k];
    out << "  " << std::left << std::setw(9) << c.type;
    if (!c.has_data) {
      out << "no matched primitives\n";
      continue;
    }
    auto mark = [](bool ok) { return ok ? "ok" : "MISSED"; };
    out << (c.Holds() ? "holds " : "misses") << "  type " << Percent(t.TypeAccuracy()) << " "
        << mark(c.type_ok) << ", centre " << Number(t.center_mm.median, " mm") << " "
        << mark(c.center_ok) << ", axis ";
    if (t.type == "sphere")
      out << "n/a";
    else
      out << Number(t.axis_deg.median, " deg") << " " << mark(c.axis_ok);
    out << ", size " << Number(t.size_percent.median, "%") << " " << mark(c.size_ok) << "\n";
  }
  return out.str();
}

}  // namespace pipeline
