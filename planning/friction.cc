#include "planning/friction.h"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace planning {
namespace internal {
namespace {

// Index order of the table below; "frictionless" is handled apart (0 with
// everything).
constexpr std::array<const char*, 6> kTableMaterials = {
    "glass", "metal", "plastic", "wood", "rubber", "stone"};

// GraspIt!'s default table (symmetric), /work/shared/reference/friction.md.
constexpr double kTable[6][6] = {
    // glass metal plastic wood rubber stone
    {0.2, 0.2, 0.2, 0.3, 1.0, 0.3},  // glass
    {0.2, 0.2, 0.2, 0.3, 1.0, 0.4},  // metal
    {0.2, 0.2, 0.3, 0.4, 1.0, 0.4},  // plastic
    {0.3, 0.3, 0.4, 0.4, 1.0, 0.6},  // wood
    {1.0, 1.0, 1.0, 1.0, 2.0, 1.5},  // rubber
    {0.3, 0.4, 0.4, 0.6, 1.5, 0.7},  // stone
};

constexpr const char* kFrictionless = "frictionless";

// Index into kTable, -1 for "frictionless"; throws for an unknown name.
int MaterialIndex(const std::string& name) {
  if (name == kFrictionless) return -1;
  for (size_t i = 0; i < kTableMaterials.size(); ++i) {
    if (name == kTableMaterials[i]) return static_cast<int>(i);
  }
  std::string known;
  for (const std::string& m : KnownMaterials())
    known += (known.empty() ? "" : ", ") + m;
  throw std::invalid_argument("FrictionCoefficient: unknown material '" + name +
                              "'; known materials: " + known);
}

}  // namespace
}  // namespace internal

const std::vector<std::string>& KnownMaterials() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names(internal::kTableMaterials.begin(),
                                   internal::kTableMaterials.end());
    names.push_back(internal::kFrictionless);
    std::sort(names.begin(), names.end());
    return names;
  }();
  return kNames;
}

bool IsKnownMaterial(const std::string& name) {
  const auto& names = KnownMaterials();
  return std::find(names.begin(), names.end(), name) != names.end();
}

double FrictionCoefficient(const std::string& a, const std::string& b) {
  const int i = internal::MaterialIndex(a);
  const int j = internal::MaterialIndex(b);
  if (i < 0 || j < 0) return 0.0;
  return internal::kTable[i][j];
}

}  // namespace planning
