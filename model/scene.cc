#include "model/scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "model/atomic_file.h"
#include "model/input_limits.h"
#include "model/pose.h"
#include "model/yaml_limits.h"

namespace model {
namespace internal {
namespace {

namespace fs = std::filesystem;

// The fields each kind of map accepts. A new optional field is one more name
// here and one more `if (const auto v = fields.Optional("name"))` in the
// matching Read* function below.
const std::vector<std::string> kTopFields = {"units", "frame", "objects", "obstacles", "arm"};
const std::vector<std::string> kArmFields = {"model", "base", "tool"};
const std::vector<std::string> kPoseFields = {"position", "orientation"};
const std::vector<std::string> kObjectFields = {"name",           "material",   "mesh",
                                                "center_of_mass", "primitives", "rests_on"};
const std::vector<std::string> kObstacleFields = {"name", "material", "mesh", "primitives"};
const std::vector<std::string> kPrimitiveFields = {
    "name", "type", "position", "orientation", "radius", "height", "size", "inliers", "rms"};
// The shape fields of each primitive type; the other shape fields are errors
// for that type.
const std::map<std::string, std::vector<std::string>> kShapeFields = {
    {"sphere", {"radius"}},
    {"cylinder", {"radius", "height"}},
    {"cone", {"radius", "height"}},
    {"box", {"size"}}};
const std::vector<std::string> kAllShapeFields = {"radius", "height", "size"};

constexpr double kQuaternionNormTol = 1e-3;

bool Contains(const std::vector<std::string>& list, const std::string& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

std::string JoinList(const std::vector<std::string>& list) {
  std::string out;
  for (const auto& s : list) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size());
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "nothing";
  }
}

// A value in the file: the node, the line to report, and its dotted path.
struct Value {
  YAML::Node node;
  YAML::Mark mark;
  std::string path;
};

// Reads values of one file, so every message names the file, the line and the
// field.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {
    dir_ = fs::absolute(fs::path(file_)).lexically_normal().parent_path();
  }

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& path,
                         const std::string& what) const {
    std::ostringstream os;
    os << file_;
    if (mark.line >= 0) os << ":" << mark.line + 1;
    os << ": ";
    if (!path.empty()) os << path << ": ";
    os << what;
    throw std::runtime_error(os.str());
  }
  [[noreturn]] void Fail(const Value& v, const std::string& what) const {
    Fail(v.mark, v.path, what);
  }

  // Lengths in the file are divided by this to give metres: 1 for m, 1000 for
  // mm. Dividing (rather than multiplying by 1e-3) gives whole millimetres
  // exactly the double of the decimal.
  void set_units_per_metre(double n) { units_per_metre_ = n; }

  double Number(const Value& v) const {
    if (!v.node.IsScalar()) Fail(v, "must be a number; got " + Describe(v.node));
    std::string s = v.node.Scalar();
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    double x = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec == std::errc() && end == s.data() + s.size() && !s.empty()) return x;
    // The YAML 1.2 spellings of infinity and not-a-number are numbers, just not
    // finite ones.
    static const std::vector<std::string> kInf = {".inf", ".Inf", ".INF"};
    static const std::vector<std::string> kNan = {".nan", ".NaN", ".NAN"};
    if (Contains(kNan, s)) return std::nan("");
    if (Contains(kInf, s)) return v.node.Scalar()[0] == '-' ? -HUGE_VAL : HUGE_VAL;
    if (s.size() > 1 && s[0] == '-' && Contains(kInf, s.substr(1))) return -HUGE_VAL;
    Fail(v, "must be a number; got " + Describe(v.node));
  }

  // A length in metres, converted from the file's units.
  double Length(const Value& v) const {
    const double x = Number(v);
    if (!std::isfinite(x)) Fail(v, "must be finite; got " + Describe(v.node));
    return x / units_per_metre_;
  }

  // A size: a length that is finite and > 0.
  double Size(const Value& v) const {
    const double x = Number(v);
    if (!std::isfinite(x) || !(x > 0)) {
      Fail(v, "must be finite and > 0; got " + v.node.Scalar());
    }
    return x / units_per_metre_;
  }

  // A length that may be zero (a fit residual).
  double NonNegativeLength(const Value& v) const {
    const double x = Number(v);
    if (!std::isfinite(x) || x < 0) Fail(v, "must be finite and >= 0; got " + v.node.Scalar());
    return x / units_per_metre_;
  }

  int Count(const Value& v) const {
    const std::string s = v.node.IsScalar() ? v.node.Scalar() : "";
    int n = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
      Fail(v, "must be a whole number; got " + Describe(v.node));
    }
    if (n < 0) Fail(v, "must be >= 0; got " + s);
    return n;
  }

  std::string Text(const Value& v) const {
    if (!v.node.IsScalar() || v.node.Scalar().empty()) {
      Fail(v, "must be a non-empty string; got " + Describe(v.node));
    }
    return v.node.Scalar();
  }

  // The elements of a list of exactly `n` entries (any n when n < 0).
  std::vector<Value> List(const Value& v, int n = -1) const {
    if (!v.node.IsSequence() || (n >= 0 && static_cast<int>(v.node.size()) != n)) {
      Fail(v, (n >= 0 ? "must be a list of " + std::to_string(n) + " numbers"
                      : std::string("must be a list")) +
                  "; got " + Describe(v.node));
    }
    std::vector<Value> out;
    for (size_t i = 0; i < v.node.size(); ++i) {
      const YAML::Node e = v.node[i];
      YAML::Mark m = e.Mark();
      if (m.line < 0) m = v.mark;
      out.push_back({e, m, v.path + "[" + std::to_string(i) + "]"});
    }
    return out;
  }

  Eigen::Vector3d Position(const Value& v) const {
    const auto e = List(v, 3);
    return Eigen::Vector3d(Length(e[0]), Length(e[1]), Length(e[2]));
  }

  std::array<double, 4> Quaternion(const Value& v) const {
    const auto e = List(v, 4);
    std::array<double, 4> q;
    for (int i = 0; i < 4; ++i) {
      q[i] = Number(e[i]);
      if (!std::isfinite(q[i])) Fail(e[i], "must be finite; got " + Describe(e[i].node));
    }
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(norm - 1.0) > kQuaternionNormTol) {
      std::ostringstream os;
      os.precision(17);
      os << "quaternion [x, y, z, w] must have norm 1 (within " << kQuaternionNormTol << "); got ["
         << q[0] << ", " << q[1] << ", " << q[2] << ", " << q[3] << "] of norm " << norm;
      Fail(v, os.str());
    }
    return q;
  }

  std::string MeshPath(const Value& v) const {
    fs::path p(Text(v));
    if (p.is_relative()) p = dir_ / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) Fail(v, "mesh file not found: " + p.string());
    return p.string();
  }

 private:
  std::string file_;
  fs::path dir_;
  double units_per_metre_ = 1.0;
};

// The fields of one map, checked against the names its kind accepts.
class Fields {
 public:
  Fields(const Reader& reader, const Value& map, const std::vector<std::string>& allowed)
      : reader_(reader), map_(map) {
    if (!map.node.IsMap()) {
      reader.Fail(map,
                  "must be a map of fields (" + JoinList(allowed) + "); got " + Describe(map.node));
    }
    for (const auto& entry : map.node) {
      // Copies: the iterator's pair is a temporary whose nodes die with it.
      const YAML::Node key = entry.first;
      const YAML::Node value = entry.second;
      const std::string name = key.IsScalar() ? key.Scalar() : "";
      const std::string path = Join(name);
      if (!key.IsScalar() || !Contains(allowed, name)) {
        reader.Fail(key.Mark(), path, "unknown field; expected one of: " + JoinList(allowed));
      }
      if (values_.count(name)) reader.Fail(key.Mark(), path, "given twice");
      values_.emplace(name, Value{value, key.Mark(), path});
    }
  }

  std::string Join(const std::string& name) const {
    return map_.path.empty() ? name : map_.path + "." + name;
  }

  std::optional<Value> Optional(const std::string& name) const {
    const auto it = values_.find(name);
    if (it == values_.end()) return std::nullopt;
    return it->second;
  }

  Value Required(const std::string& name, const std::string& why = "required") const {
    const auto v = Optional(name);
    if (!v) reader_.Fail(map_.mark, Join(name), "missing (" + why + ")");
    return *v;
  }

  // Rejects the fields in `candidates` that are present but not in `allowed`.
  void Reject(const std::vector<std::string>& candidates, const std::vector<std::string>& allowed,
              const std::string& what) const {
    for (const auto& name : candidates) {
      const auto v = Optional(name);
      if (v && !Contains(allowed, name)) {
        reader_.Fail(*v, "not a field of " + what + "; expected " + JoinList(allowed));
      }
    }
  }

  const Value& map() const { return map_; }

 private:
  const Reader& reader_;
  Value map_;
  std::map<std::string, Value> values_;
};

// The `name` value of an entry already read (so it is there and a string).
Value NameOf(const Value& entry) {
  const YAML::Node& map = entry.node;
  const YAML::Node name = map["name"];
  return Value{name, name.Mark().line >= 0 ? name.Mark() : entry.mark, entry.path + ".name"};
}

Primitive ReadPrimitive(const Reader& r, const Value& v) {
  const Fields f(r, v, kPrimitiveFields);
  const std::string name = r.Text(f.Required("name"));
  const Value type_value = f.Required("type");
  const std::string type = r.Text(type_value);
  const auto shape_fields = kShapeFields.find(type);
  if (shape_fields == kShapeFields.end()) {
    r.Fail(type_value, "unknown type '" + type + "'; expected sphere, cylinder, cone or box");
  }
  f.Reject(kAllShapeFields, shape_fields->second, "a " + type);
  const std::string need = "required for a " + type;
  const auto read_shape = [&]() -> Shape {
    if (type == "sphere") return Sphere(r.Size(f.Required("radius", need)));
    if (type == "box") {
      const auto e = r.List(f.Required("size", need), 3);
      const double x = r.Size(e[0]), y = r.Size(e[1]);
      return Box(x, y, r.Size(e[2]));
    }
    const double radius = r.Size(f.Required("radius", need));
    const double height = r.Size(f.Required("height", need));
    if (type == "cone") return Cone(radius, height);
    return Cylinder(radius, height);
  };
  const Shape shape = read_shape();
  const Eigen::Vector3d p = r.Position(f.Required("position"));
  const std::array<double, 4> q = r.Quaternion(f.Required("orientation"));
  Primitive prim{name, shape, MakePose(p, q, kQuaternionNormTol), std::nullopt, std::nullopt};
  if (const auto x = f.Optional("inliers")) prim.inliers = r.Count(*x);
  if (const auto x = f.Optional("rms")) prim.rms = r.NonNegativeLength(*x);
  return prim;
}

SceneObject ReadEntry(const Reader& r, const Value& v, bool obstacle) {
  const Fields f(r, v, obstacle ? kObstacleFields : kObjectFields);
  SceneObject object;
  object.name = r.Text(f.Required("name"));
  if (const auto x = f.Optional("material")) object.material = r.Text(*x);
  if (const auto x = f.Optional("mesh")) object.mesh_path = r.MeshPath(*x);
  if (const auto x = f.Optional("center_of_mass")) object.center_of_mass_W = r.Position(*x);
  if (const auto x = f.Optional("rests_on")) object.rests_on = r.Text(*x);
  const auto prims = f.Optional("primitives");
  if (!obstacle && !prims) f.Required("primitives");
  if (obstacle && !prims && object.mesh_path.empty()) {
    f.Required("primitives", "an obstacle needs primitives or a mesh");
  }
  if (prims) {
    const auto list = r.List(*prims);
    if (list.empty() && !(obstacle && !object.mesh_path.empty())) {
      r.Fail(*prims, "must list at least one primitive");
    }
    std::map<std::string, int> index;
    for (size_t i = 0; i < list.size(); ++i) {
      object.primitives.push_back(ReadPrimitive(r, list[i]));
      const std::string& name = object.primitives.back().name;
      if (index.count(name)) {
        r.Fail(NameOf(list[i]), "'" + name + "' is already the name of primitives[" +
                                    std::to_string(index[name]) + "]");
      }
      index[name] = static_cast<int>(i);
    }
  }
  return object;
}

Scene ReadScene(Reader& r, const YAML::Node& root, const std::string& path) {
  const Fields f(r, Value{root, root.Mark(), ""}, kTopFields);
  if (const auto u = f.Optional("units")) {
    const std::string units = r.Text(*u);
    if (units == "mm") {
      r.set_units_per_metre(1000.0);
    } else if (units != "m") {
      r.Fail(*u, "must be m or mm; got '" + units + "'");
    }
  }
  Scene scene;
  scene.source_path = path;
  if (const auto x = f.Optional("frame")) scene.frame = r.Text(*x);
  std::map<std::string, std::string> owner;  // name -> "objects[i]"
  auto read_list = [&](const Value& list_value, bool obstacle, std::vector<SceneObject>* out) {
    const auto list = r.List(list_value);
    for (size_t i = 0; i < list.size(); ++i) {
      out->push_back(ReadEntry(r, list[i], obstacle));
      const std::string& name = out->back().name;
      if (owner.count(name)) {
        r.Fail(NameOf(list[i]), "'" + name + "' is already the name of " + owner[name]);
      }
      owner[name] = list[i].path;
    }
  };
  read_list(f.Required("objects"), false, &scene.objects);
  if (const auto x = f.Optional("obstacles")) read_list(*x, true, &scene.obstacles);
  // What an object rests on is another entry of the file.
  const auto objects = r.List(f.Required("objects"));
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string& under = scene.objects[i].rests_on;
    if (under.empty()) continue;
    const Fields of(r, objects[i], kObjectFields);
    const auto x = of.Optional("rests_on");
    if (under == scene.objects[i].name) r.Fail(*x, "an object cannot rest on itself");
    if (!owner.count(under)) r.Fail(*x, "no object or obstacle is named '" + under + "'");
  }
  if (const auto x = f.Optional("arm")) {
    const Fields a(r, *x, kArmFields);
    auto pose = [&](const Value& v) {
      const Fields pf(r, v, kPoseFields);
      const Eigen::Vector3d p = r.Position(pf.Required("position"));
      return MakePose(p, r.Quaternion(pf.Required("orientation")), kQuaternionNormTol);
    };
    ArmMount arm;
    arm.model = r.Text(a.Required("model"));
    arm.X_WB = pose(a.Required("base"));
    arm.X_FH = pose(a.Required("tool"));
    scene.arm = arm;
  }
  return scene;
}

// Shortest text that reads back as exactly the same double.
std::string Num(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, res.ptr);
}

void EmitVector(YAML::Emitter& e, std::initializer_list<double> v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (double x : v) e << Num(x);
  e << YAML::EndSeq;
}

[[noreturn]] void Invalid(const std::string& where, const std::string& what) {
  throw std::invalid_argument("SceneToYaml: " + where + ": " + what);
}

bool IsRigid(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  return X.matrix().allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).isZero(1e-9) &&
         R.determinant() > 0;
}

void CheckEntry(const SceneObject& o, const std::string& where, bool obstacle) {
  if (o.name.empty()) Invalid(where, "name is empty");
  const std::string at = where + " '" + o.name + "'";
  if (o.material.empty()) Invalid(at, "material is empty");
  if (obstacle && o.center_of_mass_W) Invalid(at, "an obstacle has no center_of_mass");
  if (obstacle && !o.rests_on.empty()) Invalid(at, "an obstacle has no rests_on");
  if (o.center_of_mass_W && !o.center_of_mass_W->allFinite()) {
    Invalid(at, "center_of_mass is not finite: " + ToString(*o.center_of_mass_W));
  }
  if (o.primitives.empty() && !(obstacle && !o.mesh_path.empty())) {
    Invalid(at, obstacle ? "has neither primitives nor mesh" : "has no primitives");
  }
  std::vector<std::string> names;
  for (size_t i = 0; i < o.primitives.size(); ++i) {
    const Primitive& p = o.primitives[i];
    const std::string pat = at + ": primitives[" + std::to_string(i) + "]";
    if (p.name.empty()) Invalid(pat, "name is empty");
    if (Contains(names, p.name)) Invalid(pat, "name '" + p.name + "' is used twice");
    names.push_back(p.name);
    if (!IsRigid(p.X_WP)) {
      Invalid(pat, "pose is not a finite rigid transform: " + ToString(p.X_WP));
    }
    if (p.inliers && *p.inliers < 0) Invalid(pat, "inliers < 0: " + std::to_string(*p.inliers));
    if (p.rms && !(std::isfinite(*p.rms) && *p.rms >= 0)) {
      Invalid(pat, "rms must be finite and >= 0; got " + Num(*p.rms));
    }
  }
}

void EmitEntry(YAML::Emitter& e, const SceneObject& o, const fs::path& base) {
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << o.name;
  e << YAML::Key << "material" << YAML::Value << o.material;
  if (!o.mesh_path.empty()) {
    fs::path mesh = fs::path(o.mesh_path).lexically_normal();
    if (!base.empty() && mesh.is_absolute()) {
      const fs::path rel = mesh.lexically_relative(base);
      if (!rel.empty()) mesh = rel;
    }
    e << YAML::Key << "mesh" << YAML::Value << mesh.string();
  }
  if (o.center_of_mass_W) {
    const Eigen::Vector3d& c = *o.center_of_mass_W;
    e << YAML::Key << "center_of_mass" << YAML::Value;
    EmitVector(e, {c.x(), c.y(), c.z()});
  }
  if (!o.rests_on.empty()) e << YAML::Key << "rests_on" << YAML::Value << o.rests_on;
  if (!o.primitives.empty()) {
    e << YAML::Key << "primitives" << YAML::Value << YAML::BeginSeq;
    for (const Primitive& p : o.primitives) {
      e << YAML::BeginMap;
      e << YAML::Key << "name" << YAML::Value << p.name;
      e << YAML::Key << "type" << YAML::Value << TypeName(p.shape);
      const Eigen::Vector3d t = p.X_WP.translation();
      e << YAML::Key << "position" << YAML::Value;
      EmitVector(e, {t.x(), t.y(), t.z()});
      const auto q = QuaternionXyzw(p.X_WP.linear());
      e << YAML::Key << "orientation" << YAML::Value;
      EmitVector(e, {q[0], q[1], q[2], q[3]});
      if (const auto* s = std::get_if<Sphere>(&p.shape)) {
        e << YAML::Key << "radius" << YAML::Value << Num(s->radius());
      } else if (const auto* c = std::get_if<Cylinder>(&p.shape)) {
        e << YAML::Key << "radius" << YAML::Value << Num(c->radius());
        e << YAML::Key << "height" << YAML::Value << Num(c->height());
      } else if (const auto* k = std::get_if<Cone>(&p.shape)) {
        e << YAML::Key << "radius" << YAML::Value << Num(k->radius());
        e << YAML::Key << "height" << YAML::Value << Num(k->height());
      } else {
        const Eigen::Vector3d& size = std::get<Box>(p.shape).size();
        e << YAML::Key << "size" << YAML::Value;
        EmitVector(e, {size.x(), size.y(), size.z()});
      }
      if (p.inliers) e << YAML::Key << "inliers" << YAML::Value << std::to_string(*p.inliers);
      if (p.rms) e << YAML::Key << "rms" << YAML::Value << Num(*p.rms);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}

}  // namespace
}  // namespace internal

Scene LoadScene(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::runtime_error(path + ": cannot open scene file (" +
                             (fs::exists(path, ec) ? "not a regular file" : "no such file") + ")");
  }
  CheckFileSize(path, kMaxSceneFileBytes, "a scene file");
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error(path + ": cannot read scene file");
  internal::Reader reader(path);
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    reader.Fail(e.mark, "", "invalid YAML: " + e.msg);
  }
  model::CheckYamlNodes(root, path);
  return internal::ReadScene(reader, root, path);
}

std::string SceneToYaml(const Scene& scene, const std::string& mesh_base_dir) {
  namespace fs = std::filesystem;
  using internal::CheckEntry;
  if (scene.frame.empty()) internal::Invalid("frame", "is empty");
  std::vector<std::string> names;
  for (int pass = 0; pass < 2; ++pass) {
    const auto& list = pass == 0 ? scene.objects : scene.obstacles;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = (pass == 0 ? "objects[" : "obstacles[") + std::to_string(i) + "]";
      CheckEntry(list[i], where, pass == 1);
      if (internal::Contains(names, list[i].name)) {
        internal::Invalid(where, "name '" + list[i].name + "' is used twice");
      }
      names.push_back(list[i].name);
    }
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const std::string where = "objects[" + std::to_string(i) + "] '" + o.name + "'";
    if (o.rests_on.empty()) continue;
    if (o.rests_on == o.name) internal::Invalid(where, "rests_on itself");
    if (!internal::Contains(names, o.rests_on)) {
      internal::Invalid(where, "rests_on '" + o.rests_on + "', which is no object or obstacle");
    }
  }
  const fs::path base =
      mesh_base_dir.empty() ? fs::path() : fs::absolute(mesh_base_dir).lexically_normal();
  YAML::Emitter e;
  e << YAML::Comment("primgrasp scene: docs/model_format.md");
  e << YAML::BeginMap;
  e << YAML::Key << "units" << YAML::Value << "m";
  e << YAML::Key << "frame" << YAML::Value << scene.frame;
  for (int pass = 0; pass < 2; ++pass) {
    const auto& list = pass == 0 ? scene.objects : scene.obstacles;
    e << YAML::Key << (pass == 0 ? "objects" : "obstacles") << YAML::Value;
    if (list.empty()) {
      e << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
      continue;
    }
    e << YAML::BeginSeq;
    for (const auto& o : list) internal::EmitEntry(e, o, base);
    e << YAML::EndSeq;
  }
  if (scene.arm) {
    if (scene.arm->model.empty()) internal::Invalid("arm.model", "is empty");
    e << YAML::Key << "arm" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "model" << YAML::Value << scene.arm->model;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Isometry3d& X = k == 0 ? scene.arm->X_WB : scene.arm->X_FH;
      const char* name = k == 0 ? "base" : "tool";
      if (!internal::IsRigid(X)) {
        internal::Invalid(std::string("arm.") + name,
                          "pose is not a finite rigid transform: " + ToString(X));
      }
      const Eigen::Vector3d t = X.translation();
      const auto q = QuaternionXyzw(X.linear());
      e << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap;
      e << YAML::Key << "position" << YAML::Value;
      internal::EmitVector(e, {t.x(), t.y(), t.z()});
      e << YAML::Key << "orientation" << YAML::Value;
      internal::EmitVector(e, {q[0], q[1], q[2], q[3]});
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  if (!e.good()) throw std::logic_error("SceneToYaml: emitter error: " + e.GetLastError());
  return std::string(e.c_str()) + "\n";
}

void WriteScene(const Scene& scene, const std::string& path) {
  const std::string base =
      std::filesystem::absolute(path).lexically_normal().parent_path().string();
  const std::string text = SceneToYaml(scene, base);
  WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
}

Eigen::Vector3d VolumeCentroid(const SceneObject& object) {
  if (object.primitives.empty()) {
    throw std::invalid_argument("VolumeCentroid: object '" + object.name + "' has no primitives");
  }
  double volume = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const Primitive& p : object.primitives) {
    const double v = Volume(p);
    volume += v;
    moment += v * Centroid_W(p);
  }
  return moment / volume;
}

Eigen::Vector3d CenterOfMass(const SceneObject& object) {
  return object.center_of_mass_W ? *object.center_of_mass_W : VolumeCentroid(object);
}

const SceneObject* FindObject(const Scene& scene, const std::string& name) {
  for (const auto& o : scene.objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

std::string ToString(const SceneObject& object) {
  std::ostringstream os;
  os << object.name << " (" << object.material;
  if (!object.mesh_path.empty()) os << ", mesh " << object.mesh_path;
  if (object.center_of_mass_W) os << ", center_of_mass " << ToString(*object.center_of_mass_W);
  if (!object.rests_on.empty()) os << ", rests_on " << object.rests_on;
  os << ")";
  for (const Primitive& p : object.primitives) os << "\n  " << ToString(p);
  return os.str();
}

TriangleMesh PrimitivesMesh(const SceneObject& object, int segments) {
  TriangleMesh mesh;
  for (const auto& p : object.primitives) {
    mesh.Append(Tessellate(p.shape, segments).Transformed(p.X_WP));
  }
  return mesh;
}

}  // namespace model
