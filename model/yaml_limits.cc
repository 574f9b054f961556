#include "model/yaml_limits.h"

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <vector>

#include "model/input_limits.h"

namespace model {

void CheckYamlNodes(const YAML::Node& root, const std::string& path) {
  // Counted when met, before its children are: the walk never holds more than the limit.
  std::size_t met = 0;
  std::vector<YAML::Node> todo;
  const auto meet = [&](const YAML::Node& node) {
    if (++met > kMaxYamlNodes) {
      throw std::runtime_error(path + ": more than " + std::to_string(kMaxYamlNodes) +
                               " YAML nodes (aliases counted each time they are used)");
    }
    todo.push_back(node);
  };
  meet(root);
  while (!todo.empty()) {
    const YAML::Node node = todo.back();
    todo.pop_back();
    if (node.IsSequence()) {
      for (const YAML::Node& child : node) meet(child);
    } else if (node.IsMap()) {
      for (const auto& kv : node) {
        meet(kv.first);
        meet(kv.second);
      }
    }
  }
}

}  // namespace model
