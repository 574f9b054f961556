#pragma once
/// @file
/// Static (Coulomb) friction coefficients between a hand link's material and an
/// object's material, after GraspIt!'s default table (docs/quality.md,
/// /work/shared/reference/friction.md). The table is symmetric:
/// FrictionCoefficient(a, b) == FrictionCoefficient(b, a). Material names are
/// lower-case and matched exactly: "frictionless", "glass", "metal", "plastic",
/// "rubber", "stone", "wood". "frictionless" gives 0 with every material. The
/// paper's values: plastic links on glass 0.2, on plastic 0.3; rubber links 1.0
/// on glass, metal, plastic and wood (2.0 on rubber, 1.5 on stone).

#include <string>
#include <vector>

namespace planning {

/// The known material names, sorted.
const std::vector<std::string>& KnownMaterials();

/// True when `name` is one of KnownMaterials().
bool IsKnownMaterial(const std::string& name);

/// The friction coefficient (dimensionless, >= 0) between materials `a` and
/// `b`. Throws std::invalid_argument naming the unknown material and listing
/// the known ones.
double FrictionCoefficient(const std::string& a, const std::string& b);

}  // namespace planning
