#pragma once
/// @file
/// The limits every reader of a user's file enforces, so that a small or hostile file cannot ask
/// for gigabytes or hours. Beyond one, the reader throws std::runtime_error naming the file and the
/// limit, before it allocates for what the file asks. docs/limits.md lists them all, with the
/// limits that live beside their reader (kMaxCloudBytes, kMaxSceneFileBytes).

#include <cstddef>
#include <cstdint>
#include <string>

namespace model {

/// A hand-written text file: hand.urdf, grasp.yaml, arm.yaml, a batch manifest (each is a few
/// kilobytes; a scene file has its own kMaxSceneFileBytes, the same).
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{16} << 20;
/// A JSON file a command reads: grasps.json (a plan of many objects is a few megabytes), a
/// contacts file, a batch's summary.jsonl.
inline constexpr std::uintmax_t kMaxJsonFileBytes = std::uintmax_t{1} << 30;
/// Nesting levels of a JSON document (grasps.json uses 6).
inline constexpr int kMaxJsonDepth = 64;
/// YAML nodes a reader may meet in one file, an alias counted again each time it is used (so
/// that a few lines of anchors cannot stand for billions of nodes).
inline constexpr std::size_t kMaxYamlNodes = std::size_t{1} << 20;
/// An OctoMap file (obstacles.bt of a plan is tens of kilobytes).
inline constexpr std::uintmax_t kMaxOctreeFileBytes = std::uintmax_t{1} << 30;
/// A mesh PLY file (a reconstructed object mesh is under a megabyte).
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{1} << 30;

/// Throws std::runtime_error unless `path` is a regular file of at most `max_bytes`: "PATH: no such
/// file", "PATH: not a regular file", "PATH: N bytes, more than a WHAT may have (M MiB)".
void CheckFileSize(const std::string& path, std::uintmax_t max_bytes, const std::string& what);

}  // namespace model
