#include "hand/hand_model.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "model/input_limits.h"
#include "model/pose.h"
#include "model/shapes.h"
#include "model/yaml_limits.h"

namespace hand {
namespace internal {
namespace {

namespace fs = std::filesystem;

// Facets around curved collision surfaces: enough for pictures and contact
// normals, few enough that per-vertex queries in the planner stay cheap.
int SegmentsFor(double radius) { return radius >= 0.02 ? 32 : 16; }

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// The shortest text that reads back as v.
std::string Num(double v) {
  for (int digits = 6;; ++digits) {
    std::ostringstream s;
    s.precision(digits);
    s << v;
    if (digits >= 17 || std::stod(s.str()) == v) return s.str();
  }
}

// ----------------------------------------------------------------------------------------------
// URDF

// urdfdom reports what is wrong through console_bridge and returns null. While
// it parses, its messages are collected here so that the exception can carry
// them. console_bridge's handler is process-wide, so parses are serialised.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*,
           int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex& ConsoleMutex() {
  static std::mutex m;
  return m;
}

class ScopedCapture {
 public:
  explicit ScopedCapture(CaptureHandler* handler)
      : lock_(ConsoleMutex()),
        previous_(console_bridge::getOutputHandler()),
        level_(console_bridge::getLogLevel()) {
    console_bridge::useOutputHandler(handler);
    if (level_ > console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
    }
  }
  ~ScopedCapture() {
    console_bridge::useOutputHandler(previous_);
    console_bridge::setLogLevel(level_);
  }
  ScopedCapture(const ScopedCapture&) = delete;
  ScopedCapture& operator=(const ScopedCapture&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
  console_bridge::OutputHandler* previous_;
  console_bridge::LogLevel level_;
};

std::string ReadFile(const std::string& path) {
  model::CheckFileSize(path, model::kMaxTextFileBytes, "a hand file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return s.str();
}

// The byte offset of the first byte of `text` that is a NUL or not part of well-formed UTF-8
// (Unicode's table 3-7: no overlong forms, surrogates or code points past U+10FFFF), or npos.
// TinyXML reads a URDF as UTF-8 and takes a lead byte's length on trust: a sequence cut short by
// the end of the text sends it reading past the end of the buffer.
size_t FirstNonUtf8Byte(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    const unsigned char b = s[i];
    if (b == 0) return i;
    if (b < 0x80) {
      ++i;
      continue;
    }
    // The sequence's length and the range of its second byte; the bytes after it are 0x80-0xBF.
    size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (b >= 0xC2 && b <= 0xDF) {
      len = 2;
    } else if (b >= 0xE0 && b <= 0xEF) {
      len = 3;
      if (b == 0xE0) lo = 0xA0;
      if (b == 0xED) hi = 0x9F;
    } else if (b >= 0xF0 && b <= 0xF4) {
      len = 4;
      if (b == 0xF0) lo = 0x90;
      if (b == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (n - i < len || s[i + 1] < lo || s[i + 1] > hi) return i;
    for (size_t k = 2; k < len; ++k) {
      if (s[i + k] < 0x80 || s[i + k] > 0xBF) return i;
    }
    i += len;
  }
  return std::string::npos;
}

// The deepest element nesting of `xml` (comments, CDATA, declarations and quoted attribute
// values skipped). TinyXML parses recursively, so depth is checked before it sees the text.
int XmlDepth(const std::string& xml) {
  int depth = 0, deepest = 0;
  size_t i = 0;
  const auto skip_past = [&](const char* end) {
    const size_t at = xml.find(end, i);
    i = at == std::string::npos ? xml.size() : at + std::char_traits<char>::length(end);
  };
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      skip_past(">");
    } else if (xml.compare(i, 2, "</") == 0) {
      --depth;
      skip_past(">");
    } else {
      char quote = 0;
      size_t j = i + 1;
      for (; j < xml.size(); ++j) {
        if (quote) {
          if (xml[j] == quote) quote = 0;
        } else if (xml[j] == '"' || xml[j] == '\'') {
          quote = xml[j];
        } else if (xml[j] == '>') {
          break;
        }
      }
      if (j < xml.size() && xml[j - 1] != '/') deepest = std::max(deepest, ++depth);
      i = j;
    }
  }
  return deepest;
}

// The joints' parent and child links form a tree: no link is the child of two joints, and none is
// its own ancestor. urdfdom links each parent to its children with shared pointers and does not
// look for cycles, so a joint from a link to itself (or a loop of joints) leaks the whole model.
void CheckJointTree(const std::string& path, const TiXmlDocument& doc) {
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return;  // urdfdom says so
  struct Parent {
    std::string link, joint;
    int row;
  };
  std::map<std::string, Parent> parent_of;  // by child link
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* parent_link = parent ? parent->Attribute("link") : nullptr;
    const char* child_link = child ? child->Attribute("link") : nullptr;
    if (!parent_link || !child_link) continue;  // urdfdom names what is missing
    const char* name = j->Attribute("name");
    const Parent p{parent_link, name ? name : "", j->Row()};
    const auto [at, added] = parent_of.emplace(child_link, p);
    if (!added) {
      throw std::runtime_error(path + ":" + std::to_string(p.row) + ": joint '" + p.joint +
                               "': link '" + child_link + "' is already the child of joint '" +
                               at->second.joint + "'; a hand's links form a tree");
    }
  }
  // Each link has at most one parent, so walking up from each link finds every loop.
  std::map<std::string, int> state;  // 1: on the walk now, 2: known to reach a root
  for (const auto& start : parent_of) {
    std::vector<const std::string*> walk;
    for (const std::string* link = &start.first;;) {
      int& seen = state[*link];
      if (seen == 2) break;
      if (seen == 1) {
        const Parent& p = parent_of.at(*link);
        throw std::runtime_error(path + ":" + std::to_string(p.row) + ": joint '" + p.joint +
                                 "': link '" + *link +
                                 "' is its own ancestor; a hand's links form a tree");
      }
      seen = 1;
      walk.push_back(link);
      const auto up = parent_of.find(*link);
      if (up == parent_of.end()) break;
      link = &up->second.link;
    }
    for (const std::string* link : walk) state[*link] = 2;
  }
}

urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& path) {
  const std::string xml = ReadFile(path);
  if (const size_t at = FirstNonUtf8Byte(xml); at != std::string::npos) {
    const auto line = 1 + std::count(xml.begin(), xml.begin() + static_cast<ptrdiff_t>(at), '\n');
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(xml[at]));
    throw std::runtime_error(path + ":" + std::to_string(line) + ": not UTF-8 text: byte " + byte +
                             (xml[at] == 0 ? " (a NUL)" : " does not begin a whole character") +
                             " at offset " + std::to_string(at));
  }
  constexpr int kMaxXmlDepth = 64;  // a URDF nests 4 deep
  if (XmlDepth(xml) > kMaxXmlDepth) {
    throw std::runtime_error(path + ": XML nested deeper than " + std::to_string(kMaxXmlDepth) +
                             " elements");
  }
  {
    // urdfdom reports XML errors without their line.
    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    if (doc.Error()) {
      throw std::runtime_error(path + ":" + std::to_string(doc.ErrorRow()) +
                               ": invalid XML: " + doc.ErrorDesc());
    }
    CheckJointTree(path, doc);
  }
  CaptureHandler handler;
  urdf::ModelInterfaceSharedPtr model;
  std::string thrown;
  {
    ScopedCapture capture(&handler);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      thrown = e.what();
    }
  }
  if (!thrown.empty()) handler.messages.push_back(thrown);
  if (!model) {
    std::string why = handler.messages.empty() ? "urdfdom could not parse it"
                                               : Join(handler.messages);
    throw std::runtime_error(path + ": invalid URDF: " + why);
  }
  return model;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                       pose.rotation.z);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() =
      Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

model::TriangleMesh CollisionPiece(const std::string& path,
                                   const std::string& link, size_t index,
                                   const urdf::Collision& collision,
                                   std::vector<Link::Piece>* pieces) {
  const std::string where = path + ": link '" + link + "' <collision> " +
                            std::to_string(index + 1) + ": ";
  if (!collision.geometry)
    throw std::runtime_error(where + "has no <geometry>");
  const Eigen::Isometry3d X_LG = ToIsometry(collision.origin);
  if (!X_LG.matrix().allFinite())
    throw std::runtime_error(where + "<origin> is not finite");
  try {
    const urdf::Geometry& g = *collision.geometry;
    model::TriangleMesh mesh;
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        pieces->push_back({model::Box(b.dim.x, b.dim.y, b.dim.z), X_LG});
        mesh = model::Tessellate(model::Box(b.dim.x, b.dim.y, b.dim.z));
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        pieces->push_back({model::Cylinder(c.radius, c.length), X_LG});
        mesh = model::Tessellate(model::Cylinder(c.radius, c.length),
                                 SegmentsFor(c.radius));
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(g);
        pieces->push_back({model::Sphere(s.radius), X_LG});
        mesh =
            model::Tessellate(model::Sphere(s.radius), SegmentsFor(s.radius));
        break;
      }
      default:
        throw std::runtime_error(
            "<mesh> is not supported; use convex primitives (box, cylinder, "
            "sphere)");
    }
    return mesh.Transformed(X_LG);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(where + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + e.what());
  }
}

// ----------------------------------------------------------------------------------------------
// YAML

// Field access that names the file, the line and the field path on every
// failure.
class YamlReader {
 public:
  explicit YamlReader(std::string path) : path_(std::move(path)) {}

  const std::string& path() const { return path_; }

  std::string Where(const YAML::Node& node) const {
    const YAML::Mark m = node.Mark();
    return m.is_null() ? path_ : path_ + ":" + std::to_string(m.line + 1);
  }

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& what) const {
    throw std::runtime_error(Where(node) + ": " + field + ": " + what);
  }

  void ExpectMap(const YAML::Node& node, const std::string& field) const {
    if (!node.IsMap()) Fail(node, field, "expected a map");
  }
  void ExpectSequence(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence()) Fail(node, field, "expected a list");
  }

  // Every key of `map` must be in `allowed`.
  void CheckKeys(const YAML::Node& map, const std::string& field,
                 const std::vector<std::string>& allowed) const {
    ExpectMap(map, field);
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        Fail(kv.first, field.empty() ? key : field + "." + key,
             "unknown field '" + key + "' (expected one of: " + Join(allowed) +
                 ")");
      }
    }
  }

  YAML::Node Required(const YAML::Node& map, const std::string& field,
                      const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n) Fail(map, Path(field, key), "missing required field '" + key + "'");
    return n;
  }

  std::string String(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail(n, field, "expected a string");
    const std::string s = n.as<std::string>();
    if (s.empty()) Fail(n, field, "must not be empty");
    return s;
  }

  double Double(const YAML::Node& n, const std::string& field) const {
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
      Fail(n, field, "expected a number; got '" + Text(n) + "'");
    }
    if (!std::isfinite(v)) Fail(n, field, "must be finite; got " + Text(n));
    return v;
  }

  bool Bool(const YAML::Node& n, const std::string& field) const {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      Fail(n, field, "expected true or false; got '" + Text(n) + "'");
    }
    return v;
  }

  Eigen::VectorXd Vector(const YAML::Node& n, const std::string& field,
                         int size) const {
    if (!n.IsSequence() || static_cast<int>(n.size()) != size) {
      Fail(n, field, "expected a list of " + std::to_string(size) + " numbers");
    }
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i)
      v[i] = Double(n[i], field + "[" + std::to_string(i) + "]");
    return v;
  }

  static std::string Path(const std::string& field, const std::string& key) {
    return field.empty() ? key : field + "." + key;
  }

 private:
  static std::string Text(const YAML::Node& n) {
    if (n.IsScalar()) return n.Scalar();
    std::ostringstream s;
    s << n;
    return s.str();
  }

  std::string path_;
};

}  // namespace
}  // namespace internal

// ------------------------------------------------------------------------------------------------

Eigen::VectorXd HandModel::Preshape(const std::string& name) const {
  const auto it = preshapes_.find(name);
  if (it != preshapes_.end()) return it->second;
  std::vector<std::string> known;
  for (const auto& kv : preshapes_) known.push_back(kv.first);
  throw std::invalid_argument("hand '" + name_ + "': unknown preshape '" +
                              name + "' (known: " + internal::Join(known) +
                              ")");
}

namespace {
template <typename T>
int IndexByName(const std::vector<T>& items, const std::string& name,
                const std::string& what, const std::string& hand) {
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return static_cast<int>(i);
  }
  std::vector<std::string> known;
  for (const auto& item : items) known.push_back(item.name);
  throw std::invalid_argument("hand '" + hand + "': unknown " + what + " '" +
                              name + "' (known: " + internal::Join(known) +
                              ")");
}
}  // namespace

int HandModel::LinkIndex(const std::string& name) const {
  return IndexByName(links_, name, "link", name_);
}
int HandModel::JointIndex(const std::string& name) const {
  return IndexByName(joints_, name, "joint", name_);
}
int HandModel::DofIndex(const std::string& name) const {
  return IndexByName(dofs_, name, "DOF", name_);
}

void HandModel::SetLinkMaterial(const std::string& material) {
  if (std::find(material_options_.begin(), material_options_.end(), material) ==
      material_options_.end()) {
    throw std::invalid_argument("hand '" + name_ + "': material '" + material +
                                "' is not one of its options (" +
                                internal::Join(material_options_) + ")");
  }
  for (size_t i = 0; i < links_.size(); ++i) {
    if (!material_fixed_[i]) links_[i].material = material;
  }
}

HandModel HandModel::Load(const std::string& dir) {
  namespace fs = std::filesystem;
  using internal::Num;
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throw std::runtime_error("hand folder '" + dir + "' does not exist");
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error("hand folder '" + dir + "' is not a folder");
  const std::string urdf_path = (fs::path(dir) / "hand.urdf").string();
  const std::string yaml_path = (fs::path(dir) / "grasp.yaml").string();

  HandModel hand;
  hand.dir_ = dir;
  hand.ReadUrdf(urdf_path);
  hand.ReadGraspYaml(yaml_path, urdf_path);
  return hand;
}

// The tree, in depth-first order from the root.
void HandModel::ReadUrdf(const std::string& urdf_path) {
  using internal::Num;
  HandModel& hand = *this;
  const urdf::ModelInterfaceSharedPtr urdf = internal::ParseUrdf(urdf_path);
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) throw std::runtime_error(urdf_path + ": no root link");
  if (urdf->links_.size() > kMaxHandLinks || urdf->joints_.size() > kMaxHandLinks) {
    throw std::runtime_error(urdf_path + ": " + std::to_string(urdf->links_.size()) + " links and " +
                             std::to_string(urdf->joints_.size()) + " joints; a hand may have " +
                             std::to_string(kMaxHandLinks) + " of each");
  }
  std::vector<urdf::LinkConstSharedPtr> order;
  std::vector<urdf::JointConstSharedPtr>
      carried_by;  // the joint that carries order[i]
  std::function<void(const urdf::LinkConstSharedPtr&,
                     const urdf::JointConstSharedPtr&)>
      visit = [&](const urdf::LinkConstSharedPtr& link,
                  const urdf::JointConstSharedPtr& joint) {
        order.push_back(link);
        carried_by.push_back(joint);
        std::vector<urdf::JointConstSharedPtr> children(
            link->child_joints.begin(), link->child_joints.end());
        std::sort(
            children.begin(), children.end(),
            [](const auto& a, const auto& b) { return a->name < b->name; });
        for (const auto& j : children)
          visit(urdf->getLink(j->child_link_name), j);
      };
  visit(root, nullptr);
  if (order.size() != urdf->links_.size()) {
    std::set<std::string> reached;
    for (const auto& l : order) reached.insert(l->name);
    std::vector<std::string> missing;
    for (const auto& kv : urdf->links_) {
      if (!reached.count(kv.first)) missing.push_back(kv.first);
    }
    throw std::runtime_error(urdf_path +
                             ": links not connected to the root link '" +
                             root->name + "': " + internal::Join(missing));
  }

  for (size_t i = 0; i < order.size(); ++i) {
    Link link;
    link.name = order[i]->name;
    for (size_t c = 0; c < order[i]->collision_array.size(); ++c) {
      if (!order[i]->collision_array[c]) continue;
      link.convex_pieces_L.push_back(internal::CollisionPiece(
          urdf_path, link.name, c, *order[i]->collision_array[c], &link.pieces_L));
      link.collision_L.Append(link.convex_pieces_L.back());
    }
    link.parent_joint = i == 0 ? -1 : static_cast<int>(i) - 1;
    hand.links_.push_back(std::move(link));
  }
  for (size_t i = 1; i < order.size(); ++i) {
    const urdf::Joint& u = *carried_by[i];
    const std::string where = urdf_path + ": joint '" + u.name + "'";
    Joint j;
    j.name = u.name;
    j.parent = u.parent_link_name;
    j.child = u.child_link_name;
    j.X_PJ = internal::ToIsometry(u.parent_to_joint_origin_transform);
    if (!j.X_PJ.matrix().allFinite())
      throw std::runtime_error(where + ": <origin> is not finite");
    if (u.type == urdf::Joint::REVOLUTE || u.type == urdf::Joint::PRISMATIC) {
      const bool prismatic = u.type == urdf::Joint::PRISMATIC;
      const std::string kind = prismatic ? "prismatic" : "revolute";
      j.type = prismatic ? Joint::Type::kPrismatic : Joint::Type::kRevolute;
      j.axis_J = Eigen::Vector3d(u.axis.x, u.axis.y, u.axis.z);
      if (!j.axis_J.allFinite() || j.axis_J.norm() < 1e-9) {
        throw std::runtime_error(where +
                                 ": <axis> must be finite and non-zero; got " +
                                 model::ToString(j.axis_J));
      }
      j.axis_J.normalize();
      if (!u.limits)
        throw std::runtime_error(where + ": " + kind + " joint without <limit>");
      j.lower = u.limits->lower;
      j.upper = u.limits->upper;
      j.effort = u.limits->effort;
      if (!std::isfinite(j.effort) || j.effort < 0) {
        throw std::runtime_error(where + ": <limit> effort must be finite and >= 0; got " +
                                 Num(j.effort));
      }
      if (!std::isfinite(j.lower) || !std::isfinite(j.upper)) {
        throw std::runtime_error(where +
                                 ": <limit> lower and upper must be finite");
      }
      if (j.lower > j.upper) {
        throw std::runtime_error(where + ": <limit> lower " + Num(j.lower) +
                                 " > upper " + Num(j.upper));
      }
    } else if (u.type == urdf::Joint::FIXED) {
      j.type = Joint::Type::kFixed;
    } else {
      throw std::runtime_error(
          where + ": only revolute, prismatic and fixed joints are supported");
    }
    j.child_link = static_cast<int>(i);
    for (size_t p = 0; p < order.size(); ++p) {
      if (order[p]->name == j.parent) j.parent_link = static_cast<int>(p);
    }
    hand.joints_.push_back(std::move(j));
  }
  // Mimics: the joint each one follows must exist and move, and no chain may
  // loop.
  for (size_t i = 1; i < order.size(); ++i) {
    const urdf::Joint& u = *carried_by[i];
    if (!u.mimic) continue;
    Joint& j = hand.joints_[i - 1];
    const std::string where = urdf_path + ": joint '" + j.name +
                              "' <mimic joint=\"" + u.mimic->joint_name + "\">";
    int master = -1;
    for (size_t k = 0; k < hand.joints_.size(); ++k) {
      if (hand.joints_[k].name == u.mimic->joint_name)
        master = static_cast<int>(k);
    }
    if (master < 0) throw std::runtime_error(where + ": no such joint");
    if (j.type == Joint::Type::kFixed)
      throw std::runtime_error(where + ": a fixed joint cannot mimic");
    if (hand.joints_[master].type == Joint::Type::kFixed) {
      throw std::runtime_error(where + ": mimics a fixed joint");
    }
    if (!std::isfinite(u.mimic->multiplier) ||
        !std::isfinite(u.mimic->offset)) {
      throw std::runtime_error(where +
                               ": multiplier and offset must be finite");
    }
    j.mimic_of = master;
    j.multiplier = u.mimic->multiplier;
    j.offset = u.mimic->offset;
  }
  for (size_t i = 0; i < hand.joints_.size(); ++i) {
    std::vector<std::string> chain{hand.joints_[i].name};
    for (int k = hand.joints_[i].mimic_of; k >= 0;
         k = hand.joints_[k].mimic_of) {
      chain.push_back(hand.joints_[k].name);
      if (k == static_cast<int>(i) || chain.size() > hand.joints_.size() + 1) {
        std::string text;
        for (const auto& n : chain) text += (text.empty() ? "" : " -> ") + n;
        throw std::runtime_error(urdf_path + ": mimic cycle: " + text);
      }
    }
  }
}

void HandModel::ReadGraspYaml(const std::string& yaml_path,
                              const std::string& urdf_path) {
  using internal::Num;
  HandModel& hand = *this;
  internal::YamlReader yr(yaml_path);
  const std::string text = internal::ReadFile(yaml_path);
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(yaml_path + ":" + std::to_string(e.mark.line + 1) +
                             ": invalid YAML: " + e.msg);
  }
  model::CheckYamlNodes(doc, yaml_path);
  try {
    yr.CheckKeys(doc, "",
                 {"name", "palm_frame", "dofs", "fingers", "breakaway",
                  "preshapes", "materials", "links"});
    hand.name_ = yr.String(yr.Required(doc, "", "name"), "name");

    auto link_index = [&](const YAML::Node& n, const std::string& field) {
      const std::string name = yr.String(n, field);
      for (size_t i = 0; i < hand.links_.size(); ++i) {
        if (hand.links_[i].name == name) return static_cast<int>(i);
      }
      yr.Fail(n, field, "no link '" + name + "' in " + urdf_path);
    };
    auto joint_index = [&](const YAML::Node& n, const std::string& field) {
      const std::string name = yr.String(n, field);
      for (size_t i = 0; i < hand.joints_.size(); ++i) {
        if (hand.joints_[i].name == name) return static_cast<int>(i);
      }
      yr.Fail(n, field, "no joint '" + name + "' in " + urdf_path);
    };

    // palm_frame
    {
      const YAML::Node pf = yr.Required(doc, "", "palm_frame");
      yr.CheckKeys(pf, "palm_frame", {"link", "xyz", "quat_xyzw"});
      const YAML::Node link = yr.Required(pf, "palm_frame", "link");
      if (link_index(link, "palm_frame.link") != 0) {
        yr.Fail(link, "palm_frame.link",
                "must be the URDF root link '" + hand.links_[0].name + "'");
      }
      Eigen::Vector3d p_RH = Eigen::Vector3d::Zero();
      std::array<double, 4> q_xyzw{0, 0, 0, 1};
      if (pf["xyz"]) p_RH = yr.Vector(pf["xyz"], "palm_frame.xyz", 3);
      if (pf["quat_xyzw"]) {
        const Eigen::VectorXd q =
            yr.Vector(pf["quat_xyzw"], "palm_frame.quat_xyzw", 4);
        q_xyzw = {q[0], q[1], q[2], q[3]};
      }
      try {
        hand.X_RH_ = model::MakePose(p_RH, q_xyzw);
      } catch (const std::invalid_argument& e) {
        yr.Fail(pf, "palm_frame", e.what());
      }
    }

    // dofs
    {
      const YAML::Node dofs = yr.Required(doc, "", "dofs");
      yr.ExpectSequence(dofs, "dofs");
      if (dofs.size() == 0) yr.Fail(dofs, "dofs", "must list at least one DOF");
      for (size_t d = 0; d < dofs.size(); ++d) {
        const std::string field = "dofs[" + std::to_string(d) + "]";
        yr.CheckKeys(dofs[d], field, {"name", "joint"});
        Dof dof;
        dof.name =
            yr.String(yr.Required(dofs[d], field, "name"), field + ".name");
        const YAML::Node jn = yr.Required(dofs[d], field, "joint");
        dof.joint = joint_index(jn, field + ".joint");
        const Joint& j = hand.joints_[dof.joint];
        if (!j.moves())
          yr.Fail(jn, field + ".joint", "'" + j.name + "' is fixed");
        if (j.mimic_of >= 0) {
          yr.Fail(jn, field + ".joint",
                  "'" + j.name + "' mimics '" + hand.joints_[j.mimic_of].name +
                      "'; a DOF must drive a joint that mimics none");
        }
        for (const auto& other : hand.dofs_) {
          if (other.name == dof.name)
            yr.Fail(dofs[d], field + ".name",
                    "duplicate DOF '" + dof.name + "'");
          if (other.joint == dof.joint) {
            yr.Fail(jn, field + ".joint",
                    "joint '" + j.name + "' is already driven by DOF '" +
                        other.name + "'");
          }
        }
        dof.lower = j.lower;
        dof.upper = j.upper;
        hand.dofs_.push_back(dof);
      }
      for (const auto& j : hand.joints_) {
        if (!j.moves() || j.mimic_of >= 0) continue;
        const bool driven = std::any_of(
            hand.dofs_.begin(), hand.dofs_.end(),
            [&](const Dof& d) { return hand.joints_[d.joint].name == j.name; });
        if (!driven) {
          yr.Fail(dofs, "dofs",
                  "joint '" + j.name + "' of " + urdf_path +
                      " moves but is neither driven by a DOF nor a <mimic>");
        }
      }
    }

    // fingers
    {
      const YAML::Node fingers = yr.Required(doc, "", "fingers");
      yr.ExpectSequence(fingers, "fingers");
      for (size_t f = 0; f < fingers.size(); ++f) {
        const std::string field = "fingers[" + std::to_string(f) + "]";
        const YAML::Node fn = fingers[f];
        yr.CheckKeys(
            fn, field,
            {"name", "proximal_joint", "distal_joint", "tip_link", "p_LT"});
        Finger finger;
        finger.name =
            yr.String(yr.Required(fn, field, "name"), field + ".name");
        finger.proximal_joint =
            joint_index(yr.Required(fn, field, "proximal_joint"),
                        field + ".proximal_joint");
        const YAML::Node tn = yr.Required(fn, field, "tip_link");
        finger.tip_link = link_index(tn, field + ".tip_link");
        const Eigen::VectorXd p =
            yr.Vector(yr.Required(fn, field, "p_LT"), field + ".p_LT", 3);
        finger.p_LT = p;
        const Joint& jp = hand.joints_[finger.proximal_joint];
        if (!jp.moves()) {
          yr.Fail(fn["proximal_joint"], field + ".proximal_joint",
                  "'" + jp.name + "' is fixed");
        }
        // A two-joint finger's distal joint mimics its proximal one; a
        // one-joint finger (no distal_joint) is a prismatic jaw.
        if (const YAML::Node dn = fn["distal_joint"]) {
          finger.distal_joint = joint_index(dn, field + ".distal_joint");
          const Joint& jd = hand.joints_[finger.distal_joint];
          if (jd.mimic_of != finger.proximal_joint) {
            yr.Fail(dn, field + ".distal_joint",
                    "joint '" + jd.name +
                        "' must <mimic> the proximal joint '" + jp.name + "'");
          }
          finger.distal_ratio = jd.multiplier;
        } else if (jp.type != Joint::Type::kPrismatic) {
          yr.Fail(fn, field + ".distal_joint",
                  "missing required field 'distal_joint' (only a prismatic "
                  "proximal joint may go without one)");
        }
        // The tip link must be carried by the finger's last joint (through
        // fixed joints only), so the finger's joints move it.
        {
          const int last = finger.distal_joint >= 0 ? finger.distal_joint
                                                    : finger.proximal_joint;
          int l = finger.tip_link;
          while (l > 0 && hand.links_[l].parent_joint != last &&
                 !hand.joints_[hand.links_[l].parent_joint].moves()) {
            l = hand.joints_[hand.links_[l].parent_joint].parent_link;
          }
          if (l <= 0 || hand.links_[l].parent_joint != last) {
            yr.Fail(tn, field + ".tip_link",
                    "link '" + hand.links_[finger.tip_link].name +
                        "' is not carried by joint '" + hand.joints_[last].name +
                        "' (through fixed joints only)");
          }
        }
        for (const auto& other : hand.fingers_) {
          if (other.name == finger.name)
            yr.Fail(fn, field + ".name",
                    "duplicate finger '" + finger.name + "'");
        }
        hand.fingers_.push_back(finger);
      }
    }

    hand.breakaway_ = yr.Bool(yr.Required(doc, "", "breakaway"), "breakaway");

    // preshapes
    {
      const YAML::Node ps = yr.Required(doc, "", "preshapes");
      yr.ExpectMap(ps, "preshapes");
      std::vector<std::string> dof_names;
      for (const auto& d : hand.dofs_) dof_names.push_back(d.name);
      for (const auto& kv : ps) {
        const std::string name = yr.String(kv.first, "preshapes");
        const std::string field = "preshapes." + name;
        yr.CheckKeys(kv.second, field, dof_names);
        Eigen::VectorXd v(static_cast<int>(hand.dofs_.size()));
        for (size_t d = 0; d < hand.dofs_.size(); ++d) {
          const Dof& dof = hand.dofs_[d];
          const std::string dfield = field + "." + dof.name;
          const YAML::Node vn = yr.Required(kv.second, field, dof.name);
          v[d] = yr.Double(vn, dfield);
          if (v[d] < dof.lower || v[d] > dof.upper) {
            yr.Fail(vn, dfield,
                    "value " + Num(v[d]) + " outside the DOF's limits [" +
                        Num(dof.lower) + ", " + Num(dof.upper) + "]");
          }
        }
        hand.preshapes_[name] = v;
      }
    }

    // materials and links
    {
      const YAML::Node mats = yr.Required(doc, "", "materials");
      yr.CheckKeys(mats, "materials", {"default", "options"});
      const std::string def = yr.String(
          yr.Required(mats, "materials", "default"), "materials.default");
      const YAML::Node opts = yr.Required(mats, "materials", "options");
      yr.ExpectSequence(opts, "materials.options");
      for (size_t i = 0; i < opts.size(); ++i) {
        hand.material_options_.push_back(
            yr.String(opts[i], "materials.options[" + std::to_string(i) + "]"));
      }
      auto check_option = [&](const YAML::Node& n, const std::string& field,
                              const std::string& m) {
        if (std::find(hand.material_options_.begin(),
                      hand.material_options_.end(),
                      m) == hand.material_options_.end()) {
          yr.Fail(n, field,
                  "material '" + m + "' is not in materials.options (" +
                      internal::Join(hand.material_options_) + ")");
        }
      };
      check_option(mats["default"], "materials.default", def);

      const YAML::Node links = yr.Required(doc, "", "links");
      yr.ExpectMap(links, "links");
      hand.material_fixed_.assign(hand.links_.size(), false);
      std::vector<bool> listed(hand.links_.size(), false);
      for (const auto& kv : links) {
        const std::string field = "links." + yr.String(kv.first, "links");
        const int l = link_index(kv.first, field);
        if (listed[l]) yr.Fail(kv.first, field, "listed twice");
        listed[l] = true;
        yr.CheckKeys(kv.second, field, {"contact", "material"});
        Link& link = hand.links_[l];
        link.can_contact = yr.Bool(yr.Required(kv.second, field, "contact"),
                                   field + ".contact");
        link.material = def;
        if (kv.second["material"]) {
          link.material = yr.String(kv.second["material"], field + ".material");
          check_option(kv.second["material"], field + ".material",
                       link.material);
          hand.material_fixed_[l] = true;
        }
      }
      for (size_t l = 0; l < listed.size(); ++l) {
        if (!listed[l]) {
          yr.Fail(links, "links",
                  "link '" + hand.links_[l].name + "' of " + urdf_path +
                      " is not listed");
        }
      }
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(yaml_path + ":" + std::to_string(e.mark.line + 1) +
                             ": " + e.msg);
  }
}

bool HandModel::parallel_jaw() const {
  if (fingers_.empty()) return false;
  for (const auto& f : fingers_) {
    if (f.distal_joint >= 0 ||
        joints_[f.proximal_joint].type != Joint::Type::kPrismatic) {
      return false;
    }
  }
  return true;
}

}  // namespace hand
