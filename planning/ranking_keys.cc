#include "planning/ranking_keys.h"

#include <array>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace planning {

RankingKeys RankingKeysWithout(const std::string& without) {
  RankingKeys keys;
  const std::array<std::pair<const char*, bool*>, 8> names{{{"check", &keys.check},
                                                            {"weight", &keys.weight},
                                                            {"bare", &keys.bare},
                                                            {"clear", &keys.clear},
                                                            {"critical", &keys.critical},
                                                            {"epsilon", &keys.epsilon},
                                                            {"friction", &keys.friction},
                                                            {"shifted", &keys.shifted}}};
  if (without.empty()) return keys;
  std::istringstream list(without);
  for (std::string name; std::getline(list, name, ',');) {
    bool* key = nullptr;
    for (const auto& [known, flag] : names) {
      if (name == known) key = flag;
    }
    if (key == nullptr) {
      throw std::invalid_argument("ranking_without: unknown key \"" + name +
                                  "\" (the keys: check, weight, bare, clear, critical, "
                                  "epsilon, friction, shifted)");
    }
    if (!*key) throw std::invalid_argument("ranking_without: \"" + name + "\" given twice");
    *key = false;
  }
  if (without.back() == ',') throw std::invalid_argument("ranking_without: a trailing comma");
  return keys;
}

}  // namespace planning
