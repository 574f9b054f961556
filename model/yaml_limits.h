#pragma once
// The YAML half of input_limits.h, for the readers that use yaml-cpp (scene, grasp.yaml, arm.yaml).
// Internal to the library: it names yaml-cpp's Node.

#include <string>

namespace YAML {
class Node;
}

namespace model {

/// Throws std::runtime_error "PATH: more than kMaxYamlNodes YAML nodes (aliases counted each time
/// they are used)" when walking `root` would meet more nodes than that. yaml-cpp shares an
/// anchored node among its aliases, so the file's size does not bound the walk; this does. The
/// nesting depth is bounded by yaml-cpp itself (it refuses deeper than 2000 levels).
void CheckYamlNodes(const YAML::Node& root, const std::string& path);

}  // namespace model
