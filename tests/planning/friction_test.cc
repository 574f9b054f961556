#include "planning/friction.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/common/test_util.h"

namespace planning {
namespace {

TEST(FrictionTest, GivesThePapersValues) {
  // Plastic Barrett links on glass or plastic objects; rubber links.
  EXPECT_EQ(FrictionCoefficient("plastic", "glass"), 0.2);
  EXPECT_EQ(FrictionCoefficient("plastic", "plastic"), 0.3);
  for (const char* object : {"glass", "metal", "plastic", "wood"}) {
    EXPECT_EQ(FrictionCoefficient("rubber", object), 1.0) << object;
  }
  EXPECT_EQ(FrictionCoefficient("rubber", "rubber"), 2.0);
  EXPECT_EQ(FrictionCoefficient("stone", "wood"), 0.6);
}

TEST(FrictionTest, IsSymmetricAndFrictionlessIsZero) {
  for (const std::string& a : KnownMaterials()) {
    EXPECT_TRUE(IsKnownMaterial(a));
    EXPECT_EQ(FrictionCoefficient(a, "frictionless"), 0.0) << a;
    for (const std::string& b : KnownMaterials()) {
      EXPECT_EQ(FrictionCoefficient(a, b), FrictionCoefficient(b, a))
          << a << " " << b;
      EXPECT_GE(FrictionCoefficient(a, b), 0.0);
    }
  }
  EXPECT_EQ(KnownMaterials().size(), 7u);
}

TEST(FrictionTest, UnknownMaterialNamesItAndListsKnownOnes) {
  EXPECT_FALSE(IsKnownMaterial("Glass"));
  EXPECT_THROW_MESSAGE(FrictionCoefficient("plastic", "velvet"),
                       "unknown material 'velvet'; known materials: "
                       "frictionless, glass, metal, plastic, "
                       "rubber, stone, wood");
  EXPECT_THROW_MESSAGE(FrictionCoefficient("", "glass"), "unknown material ''");
}

}  // namespace
}  // namespace planning
