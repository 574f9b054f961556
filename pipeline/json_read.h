#pragma once
// Reading JSON files the user gave, with errors that name the file and the field:
// "grasps.json: objects[0].grasps[3].start_pose.position: expected 3 numbers; got [1,2]".

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pipeline {

/// The bad value as the user wrote it, shortened to 60 characters.
std::string Shown(const nlohmann::json& v);

/// Throws std::runtime_error "file: field: what".
[[noreturn]] void Bad(const std::string& file, const std::string& field, const std::string& what);

/// Parses `text`; throws naming `source` when it is not JSON or nests deeper than
/// model::kMaxJsonDepth levels.
nlohmann::json ParseJsonText(const std::string& text, const std::string& source);

/// Reads and parses `path` (ParseJsonText); throws naming the file when it cannot be read, is
/// larger than model::kMaxJsonFileBytes or is not JSON.
nlohmann::json ReadJsonFile(const std::string& path);

/// Throws naming `where + key` for a key of `object` not in `known`.
void CheckKeys(const nlohmann::json& object, const std::vector<std::string>& known,
               const std::string& file, const std::string& where);

/// object[key], or throws "file: field: missing".
const nlohmann::json& Required(const nlohmann::json& object, const char* key,
                               const std::string& file, const std::string& field);

/// A finite number, or throws naming the field.
double Number(const nlohmann::json& v, const std::string& file, const std::string& field);

/// A string, or throws naming the field.
std::string String(const nlohmann::json& v, const std::string& file, const std::string& field);

/// [x, y, z] of finite numbers, or throws naming the field.
Eigen::Vector3d Vector3(const nlohmann::json& v, const std::string& file, const std::string& field);

/// {"position": [x, y, z], "orientation": [x, y, z, w]} (a unit quaternion within 1e-3, then
/// normalised), or throws naming the field.
Eigen::Isometry3d Pose(const nlohmann::json& v, const std::string& file, const std::string& field);

}  // namespace pipeline
