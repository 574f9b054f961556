#include "arm/arm_model.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "arm/dh.h"
#include "model/data_dir.h"
#include "model/input_limits.h"
#include "model/pose.h"
#include "model/yaml_limits.h"

namespace arm {
namespace internal {
namespace {

namespace fs = std::filesystem;

constexpr double kStructureTol = 1e-9;  // DH values the IK relies on (rad or m)

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string Joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Reads arm.yaml: every failure names the file, the line (1-based) and the dotted field.
class ArmYaml {
 public:
  explicit ArmYaml(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& field,
                         const std::string& what) const {
    std::string where = path_;
    const YAML::Mark mark = at.Mark();
    if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1);
    throw std::runtime_error(where + ": " + (field.empty() ? "" : field + ": ") + what);
  }

  // The map's keys must be among `allowed`, each once; returns the map.
  YAML::Node Map(const YAML::Node& node, const std::string& field,
                 const std::vector<std::string>& allowed) const {
    if (!node.IsMap()) Fail(node, field, "expected a map of fields (" + Joined(allowed) + ")");
    std::vector<std::string> seen;
    for (const auto& kv : node) {
      const YAML::Node key = kv.first;
      const std::string name = key.IsScalar() ? key.Scalar() : "";
      const std::string at = field.empty() ? name : field + "." + name;
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
        Fail(key, at, "unknown field; expected one of: " + Joined(allowed));
      if (std::find(seen.begin(), seen.end(), name) != seen.end()) Fail(key, at, "given twice");
      seen.push_back(name);
    }
    return node;
  }

  YAML::Node Get(const YAML::Node& map, const std::string& field, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n) Fail(map, Sub(field, key), "missing required field");
    return n;
  }

  double Number(const YAML::Node& n, const std::string& field) const {
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v))
      Fail(n, field, "expected a number; got '" + Text(n) + "'");
    if (!std::isfinite(v)) Fail(n, field, "must be finite; got " + Text(n));
    return v;
  }

  double Positive(const YAML::Node& n, const std::string& field) const {
    const double v = Number(n, field);
    if (!(v > 0)) Fail(n, field, "must be > 0; got " + Text(n));
    return v;
  }

  std::string String(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar() || n.Scalar().empty()) Fail(n, field, "expected a non-empty string");
    return n.Scalar();
  }

  YAML::Node List(const YAML::Node& n, const std::string& field, int size = -1) const {
    if (!n.IsSequence() || (size >= 0 && static_cast<int>(n.size()) != size)) {
      Fail(n, field,
           size >= 0 ? "expected a list of " + std::to_string(size) + " entries; got " + Text(n)
                     : "expected a list; got " + Text(n));
    }
    return n;
  }

  std::vector<double> Numbers(const YAML::Node& n, const std::string& field, int size) const {
    List(n, field, size);
    std::vector<double> v;
    for (int i = 0; i < size; ++i) v.push_back(Number(n[i], field + "[" + std::to_string(i) + "]"));
    return v;
  }

  static std::string Sub(const std::string& field, const std::string& key) {
    return field.empty() ? key : field + "." + key;
  }

 private:
  static std::string Text(const YAML::Node& n) {
    if (n.IsScalar()) return n.Scalar();
    if (n.IsSequence()) return "a list of " + std::to_string(n.size());
    return n.IsMap() ? "a map" : "nothing";
  }

  std::string path_;
};

DhJoint ReadJoint(const ArmYaml& y, const YAML::Node& n, const std::string& field) {
  y.Map(n, field, {"name", "d", "a", "alpha", "theta_offset", "lower", "upper"});
  DhJoint j;
  j.name = y.String(y.Get(n, field, "name"), field + ".name");
  j.d = y.Number(y.Get(n, field, "d"), field + ".d");
  j.a = y.Number(y.Get(n, field, "a"), field + ".a");
  j.alpha = y.Number(y.Get(n, field, "alpha"), field + ".alpha");
  if (n["theta_offset"]) j.theta_offset = y.Number(n["theta_offset"], field + ".theta_offset");
  j.lower = y.Number(y.Get(n, field, "lower"), field + ".lower");
  j.upper = y.Number(y.Get(n, field, "upper"), field + ".upper");
  if (j.lower > j.upper) {
    y.Fail(n, field, "lower " + Num(j.lower) + " > upper " + Num(j.upper));
  }
  return j;
}

ArmLink::Piece ReadPiece(const ArmYaml& y, const YAML::Node& n, const std::string& field) {
  y.Map(n, field, {"type", "radius", "height", "size", "position", "orientation"});
  const std::string type = y.String(y.Get(n, field, "type"), field + ".type");
  const std::map<std::string, std::vector<std::string>> kFieldsOf = {
      {"sphere", {"radius"}}, {"cylinder", {"radius", "height"}}, {"box", {"size"}}};
  const auto it = kFieldsOf.find(type);
  if (it == kFieldsOf.end()) {
    y.Fail(n["type"], field + ".type",
           "unknown shape type '" + type + "'; expected sphere, cylinder or box");
  }
  for (const std::string key : {"radius", "height", "size"}) {
    const bool wanted = std::count(it->second.begin(), it->second.end(), key) > 0;
    if (n[key] && !wanted) y.Fail(n[key], field + "." + key, "not a field of a " + type);
  }
  auto get = [&](const std::string& key) { return y.Get(n, field, key); };
  ArmLink::Piece piece{model::Sphere(1), Eigen::Isometry3d::Identity()};
  if (type == "sphere") {
    piece.shape = model::Sphere(y.Positive(get("radius"), field + ".radius"));
  } else if (type == "cylinder") {
    piece.shape = model::Cylinder(y.Positive(get("radius"), field + ".radius"),
                                  y.Positive(get("height"), field + ".height"));
  } else {
    const YAML::Node size = get("size");
    y.List(size, field + ".size", 3);
    piece.shape =
        model::Box(y.Positive(size[0], field + ".size[0]"), y.Positive(size[1], field + ".size[1]"),
                   y.Positive(size[2], field + ".size[2]"));
  }
  const auto p = y.Numbers(get("position"), field + ".position", 3);
  std::array<double, 4> q{0, 0, 0, 1};
  if (n["orientation"]) {
    const auto v = y.Numbers(n["orientation"], field + ".orientation", 4);
    std::copy(v.begin(), v.end(), q.begin());
  }
  try {
    piece.X_LG = model::MakePose(Eigen::Vector3d(p[0], p[1], p[2]), q);
  } catch (const std::invalid_argument& e) {
    y.Fail(n["orientation"], field + ".orientation", e.what());
  }
  return piece;
}

// The closed-form IK solves one geometry; say which value of which joint breaks it.
void CheckIkGeometry(const ArmYaml& y, const YAML::Node& joints, const std::vector<DhJoint>& j) {
  const std::array<double, 6> kAlpha{M_PI / 2, 0, -M_PI / 2, M_PI / 2, -M_PI / 2, 0};
  const std::string why = " (the closed-form IK needs the Puma geometry: docs/arm.md)";
  for (int i = 0; i < 6; ++i) {
    const std::string field = "joints[" + std::to_string(i) + "]";
    if (std::abs(j[i].alpha - kAlpha[i]) > kStructureTol) {
      y.Fail(joints[i], field + ".alpha",
             "must be " + Num(kAlpha[i]) + "; got " + Num(j[i].alpha) + why);
    }
    const bool a_zero = i == 0 || i >= 3;
    if (a_zero && std::abs(j[i].a) > kStructureTol)
      y.Fail(joints[i], field + ".a", "must be 0; got " + Num(j[i].a) + why);
  }
  if (!(j[1].a > kStructureTol))
    y.Fail(joints[1], "joints[1].a", "must be > 0; got " + Num(j[1].a) + why);
  if (std::abs(j[4].d) > kStructureTol)
    y.Fail(joints[4], "joints[4].d", "must be 0 (a spherical wrist); got " + Num(j[4].d) + why);
}

}  // namespace

// A_i = Rz(θ) · Tz(d) · Tx(a) · Rx(α).
Eigen::Isometry3d DhTransform(const DhJoint& j, double q) {
  const double theta = q + j.theta_offset;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(j.alpha), sa = std::sin(j.alpha);
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
  A.linear() << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,            //
      0, sa, ca;
  A.translation() << j.a * ct, j.a * st, j.d;
  return A;
}

namespace {

void CheckFinite(const JointVector& q, const std::string& what) {
  if (!q.allFinite()) throw std::invalid_argument(what + ": q must be finite; got " + ToString(q));
}

}  // namespace
}  // namespace internal

ArmModel ArmModel::Load(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error("arm folder '" + dir + "' is not a folder");
  const std::string path = (fs::path(dir) / "arm.yaml").string();
  model::CheckFileSize(path, model::kMaxTextFileBytes, "an arm file");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error(path + ": cannot read");
  YAML::Node doc;
  try {
    doc = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) +
                             ": invalid YAML: " + e.msg);
  }
  model::CheckYamlNodes(doc, path);
  const internal::ArmYaml y(path);
  y.Map(doc, "", {"name", "joints", "links"});
  ArmModel arm;
  arm.dir_ = dir;
  arm.name_ = y.String(y.Get(doc, "", "name"), "name");
  const YAML::Node joints = y.List(y.Get(doc, "", "joints"), "joints", kNumJoints);
  for (int i = 0; i < kNumJoints; ++i)
    arm.joints_.push_back(internal::ReadJoint(y, joints[i], "joints[" + std::to_string(i) + "]"));
  internal::CheckIkGeometry(y, joints, arm.joints_);
  const YAML::Node links = y.List(y.Get(doc, "", "links"), "links", kNumJoints + 1);
  for (int i = 0; i <= kNumJoints; ++i) {
    const std::string field = "links[" + std::to_string(i) + "]";
    const YAML::Node n = y.Map(links[i], field, {"name", "shapes"});
    ArmLink link;
    link.name = y.String(y.Get(n, field, "name"), field + ".name");
    const YAML::Node shapes = y.List(y.Get(n, field, "shapes"), field + ".shapes");
    for (size_t s = 0; s < shapes.size(); ++s) {
      link.pieces_L.push_back(
          internal::ReadPiece(y, shapes[s], field + ".shapes[" + std::to_string(s) + "]"));
    }
    arm.links_.push_back(std::move(link));
  }
  return arm;
}

JointVector ArmModel::lower() const {
  JointVector v;
  for (int i = 0; i < kNumJoints; ++i) v[i] = joints_[i].lower;
  return v;
}

JointVector ArmModel::upper() const {
  JointVector v;
  for (int i = 0; i < kNumJoints; ++i) v[i] = joints_[i].upper;
  return v;
}

std::vector<Eigen::Isometry3d> ArmModel::LinkPoses(const JointVector& q) const {
  internal::CheckFinite(q, "ArmModel::LinkPoses");
  std::vector<Eigen::Isometry3d> X_BL{Eigen::Isometry3d::Identity()};
  for (int i = 0; i < kNumJoints; ++i)
    X_BL.push_back(X_BL.back() * internal::DhTransform(joints_[i], q[i]));
  return X_BL;
}

Eigen::Isometry3d ArmModel::ForwardKinematics(const JointVector& q) const {
  internal::CheckFinite(q, "ArmModel::ForwardKinematics");
  return LinkPoses(q).back();
}

bool ArmModel::WithinLimits(const JointVector& q, double tol) const {
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(q[i]) || q[i] < joints_[i].lower - tol || q[i] > joints_[i].upper + tol)
      return false;
  }
  return true;
}

std::vector<JointVector> ArmModel::WrapIntoLimits(const JointVector& q) const {
  std::vector<JointVector> out;
  constexpr double kMaxTurns = 1e6;  // beyond this many radians, turns are not worth counting
  if (!q.allFinite() || q.cwiseAbs().maxCoeff() > kMaxTurns) return out;
  out.push_back(q);
  for (int i = 0; i < kNumJoints; ++i) {
    const DhJoint& j = joints_[i];
    // Every turn q_i + 2πk in range (k = 0 gives q_i itself, unchanged), in increasing order.
    std::vector<double> values;
    const int k_low = static_cast<int>(std::ceil((j.lower - kLimitTol - q[i]) / (2 * M_PI)));
    const int k_high = static_cast<int>(std::floor((j.upper + kLimitTol - q[i]) / (2 * M_PI)));
    for (int k = k_low; k <= k_high; ++k) values.push_back(k == 0 ? q[i] : q[i] + 2 * M_PI * k);
    if (values.empty()) return {};
    std::vector<JointVector> next;
    for (const auto& partial : out) {
      for (double v : values) {
        next.push_back(partial);
        next.back()[i] = v;
      }
    }
    out = std::move(next);
  }
  return out;
}

std::optional<size_t> NearestSolution(const std::vector<JointVector>& solutions,
                                      const JointVector& q_previous) {
  internal::CheckFinite(q_previous, "NearestSolution");
  std::optional<size_t> best;
  double best_distance = 0;
  for (size_t i = 0; i < solutions.size(); ++i) {
    const double distance = (solutions[i] - q_previous).norm();
    if (!best || distance < best_distance) {
      best = i;
      best_distance = distance;
    }
  }
  return best;
}

model::TriangleMesh PosedArmMesh(const ArmModel& arm, const JointVector& q) {
  const auto X_BL = arm.LinkPoses(q);
  model::TriangleMesh mesh;
  for (size_t l = 0; l < arm.links().size(); ++l) {
    // Alternating shades so neighbouring links stand apart in a picture.
    const std::uint8_t shade = l % 2 == 0 ? 150 : 190;
    for (const auto& piece : arm.links()[l].pieces_L) {
      model::TriangleMesh part =
          model::Tessellate(piece.shape, 24).Transformed(X_BL[l] * piece.X_LG);
      part.Paint({shade, shade, static_cast<std::uint8_t>(shade + 15)});
      mesh.Append(part);
    }
  }
  return mesh;
}

std::string ToString(const JointVector& q) {
  const Eigen::IOFormat format(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", ", ", "", "",
                               "q=[", "]");
  std::ostringstream s;
  s << q.transpose().format(format);
  return s.str();
}

std::string BundledArmDir(const std::string& name) {
  return model::FindBundledDir("arms/" + name, "arm.yaml", "the bundled arm '" + name + "'");
}

}  // namespace arm
