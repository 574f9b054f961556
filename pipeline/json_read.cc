#include "pipeline/json_read.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "model/input_limits.h"

namespace pipeline {

std::string Shown(const nlohmann::json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

void Bad(const std::string& file, const std::string& field, const std::string& what) {
  throw std::runtime_error(file + ": " + field + ": " + what);
}

nlohmann::json ParseJsonText(const std::string& text, const std::string& source) {
  // Refused while parsing, before the deep document exists: printing or walking one recurses.
  const nlohmann::json::parser_callback_t depth = [&](int level, nlohmann::json::parse_event_t,
                                                      nlohmann::json&) {
    if (level > model::kMaxJsonDepth) {
      throw std::runtime_error(source + ": nested deeper than " +
                               std::to_string(model::kMaxJsonDepth) + " levels");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, depth);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    const size_t cut = what.find("] ");
    if (cut != std::string::npos) what = what.substr(cut + 2);
    throw std::runtime_error(source + ": not valid JSON: " + what);
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": cannot open file");
  model::CheckFileSize(path, model::kMaxJsonFileBytes, "a JSON file");  // before open: a FIFO blocks
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return ParseJsonText(text, path);
}

void CheckKeys(const nlohmann::json& object, const std::vector<std::string>& known,
               const std::string& file, const std::string& where) {
  for (const auto& item : object.items()) {
    bool ok = false;
    for (const std::string& k : known) ok = ok || item.key() == k;
    if (!ok) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      Bad(file, where + item.key(), "unknown field; expected " + list);
    }
  }
}

const nlohmann::json& Required(const nlohmann::json& object, const char* key,
                               const std::string& file, const std::string& field) {
  if (!object.is_object() || !object.contains(key)) Bad(file, field, "missing");
  return object.at(key);
}

double Number(const nlohmann::json& v, const std::string& file, const std::string& field) {
  if (!v.is_number()) Bad(file, field, "expected a number; got " + Shown(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) Bad(file, field, "expected a finite number; got " + Shown(v));
  return x;
}

std::string String(const nlohmann::json& v, const std::string& file, const std::string& field) {
  if (!v.is_string()) Bad(file, field, "expected a string; got " + Shown(v));
  return v.get<std::string>();
}

namespace {
Eigen::VectorXd Numbers(const nlohmann::json& v, int n, const std::string& file,
                        const std::string& field) {
  bool ok = v.is_array() && static_cast<int>(v.size()) == n;
  for (int i = 0; ok && i < n; ++i) ok = v[i].is_number();
  if (!ok) Bad(file, field, "expected " + std::to_string(n) + " numbers; got " + Shown(v));
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) {
    out[i] = v[i].get<double>();
    if (!std::isfinite(out[i])) {
      Bad(file, field, "expected " + std::to_string(n) + " finite numbers; got " + Shown(v));
    }
  }
  return out;
}
}  // namespace

Eigen::Vector3d Vector3(const nlohmann::json& v, const std::string& file,
                        const std::string& field) {
  return Numbers(v, 3, file, field);
}

Eigen::Isometry3d Pose(const nlohmann::json& v, const std::string& file, const std::string& field) {
  if (!v.is_object()) Bad(file, field, "expected {position, orientation}; got " + Shown(v));
  const Eigen::Vector3d p =
      Vector3(Required(v, "position", file, field + ".position"), file, field + ".position");
  const Eigen::VectorXd q = Numbers(Required(v, "orientation", file, field + ".orientation"), 4,
                                    file, field + ".orientation");
  if (std::abs(q.norm() - 1) > 1e-3) {
    Bad(file, field + ".orientation",
        "expected a unit quaternion [x, y, z, w]; got norm " + std::to_string(q.norm()));
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

}  // namespace pipeline
