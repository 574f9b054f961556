#include "planning/grasp_generation.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "model/pose.h"
#include "tests/common/test_util.h"

namespace planning {
namespace {

constexpr double kTol = 1e-9;  // exact geometry: only rounding error

model::Primitive Make(const model::Shape& shape, const Eigen::Isometry3d& X_WP = Eigen::Isometry3d::Identity()) {
  return model::Primitive{"p", shape, X_WP, std::nullopt, std::nullopt};
}

Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.3, -0.2, 0.5);
  return X;
}

// Distance from point q to the line through p with direction u.
double LineDistance(const Eigen::Vector3d& q, const Eigen::Vector3d& p, const Eigen::Vector3d& u) {
  return ((q - p) - (q - p).dot(u) * u).norm();
}

TEST(GraspGenerationTest, EveryStartStandsOffItsTargetAlongMinusZAndIsRightHanded) {
  GenerationOptions o;
  o.standoff = 0.08;
  for (const model::Shape& s : {model::Shape(model::Sphere(0.05)), model::Shape(model::Cylinder(0.04, 0.1)),
                                model::Shape(model::Cone(0.06, 0.1)), model::Shape(model::Box(0.2, 0.05, 0.03))}) {
    for (const auto& c : GenerateGrasps(Make(s, SomePose()), o)) {
      const Eigen::Matrix3d R = c.X_WH_start.linear();
      EXPECT_NEAR(R.determinant(), 1.0, kTol);
      EXPECT_TRUE(testing_util::CompareMatrices(R.transpose() * R, Eigen::Matrix3d::Identity(), kTol));
      EXPECT_TRUE(testing_util::CompareMatrices(c.X_WH_start.translation() + 0.08 * R.col(2), c.p_W_target, kTol))
          << c.rule;
    }
  }
}

TEST(GraspGenerationTest, SphereApproachesPassThroughTheCentreWithSphericalPreshape) {
  const auto X = SomePose();
  const auto cs = GenerateGrasps(Make(model::Sphere(0.05), X), GenerationOptions{});
  // Default: 6 divisions -> elevations -90, -30, 30, 90: 2 rings of 6 and 2 poles, 4 rotations.
  EXPECT_EQ(cs.size(), (2u * 6 + 2) * 4);
  for (const auto& c : cs) {
    EXPECT_EQ(c.rule, "sphere");
    EXPECT_EQ(c.preshape, "spherical");
    EXPECT_LT(LineDistance(X.translation(), c.X_WH_start.translation(), c.X_WH_start.linear().col(2)), kTol);
    EXPECT_NEAR((c.p_W_target - X.translation()).norm(), 0.05, kTol);
  }
}

TEST(GraspGenerationTest, CylinderSideApproachesTheAxisWithWrapAndPinchThumbs) {
  const auto X = SomePose();
  const Eigen::Vector3d axis = X.linear().col(2), centre = X.translation();
  int wrap = 0, pinch = 0, end = 0;
  for (const auto& c : GenerateGrasps(Make(model::Cylinder(0.04, 0.1), X), GenerationOptions{})) {
    const Eigen::Vector3d z = c.X_WH_start.linear().col(2), x = c.X_WH_start.linear().col(0);
    if (c.rule == "cylinder_side") {
      EXPECT_EQ(c.preshape, "cylindrical");
      EXPECT_NEAR(z.dot(axis), 0.0, kTol);  // perpendicular to the side surface
      // The approach line meets the axis: the common perpendicular has zero length.
      const Eigen::Vector3d w = c.p_W_target - centre;
      EXPECT_NEAR(w.dot(z.cross(axis).normalized()), 0.0, kTol);
      if (std::abs(x.dot(axis)) < kTol) ++wrap;
      else if (std::abs(std::abs(x.dot(axis)) - 1) < kTol) ++pinch;
      else ADD_FAILURE() << "thumb neither perpendicular nor parallel to the axis";
    } else {
      EXPECT_EQ(c.rule, "cylinder_end");
      EXPECT_EQ(c.preshape, "spherical");
      EXPECT_NEAR(std::abs(z.dot(axis)), 1.0, kTol);  // palm parallel to the end face
      EXPECT_LT(LineDistance(c.p_W_target, centre, axis), kTol);  // on the axis
      ++end;
    }
  }
  // h = 0.1 m -> 3 planes, 8 divisions, 1 flip; 8 pinches; 2 ends x 4 rotations.
  EXPECT_EQ(wrap, 3 * 8);
  EXPECT_EQ(pinch, 8);
  EXPECT_EQ(end, 8);
}

TEST(GraspGenerationTest, BoxPalmFacesAFaceAndThumbIsNormalToTheContactFaces) {
  const auto X = SomePose();
  const auto cs = GenerateGrasps(Make(model::Box(0.2, 0.05, 0.03), X), GenerationOptions{});
  ASSERT_FALSE(cs.empty());
  for (const auto& c : cs) {
    EXPECT_EQ(c.rule, "box");
    EXPECT_EQ(c.preshape, "cylindrical");
    const Eigen::Matrix3d R_PH = X.linear().transpose() * c.X_WH_start.linear();
    // Approach and thumb are both along box axes, and different ones.
    for (int col : {0, 2}) {
      EXPECT_NEAR(R_PH.col(col).cwiseAbs().maxCoeff(), 1.0, kTol);
    }
    const Eigen::Vector3d p_P = X.inverse() * c.p_W_target;
    // The target lies on the face the palm faces.
    int k;
    R_PH.col(2).cwiseAbs().maxCoeff(&k);
    EXPECT_NEAR(std::abs(p_P[k]), model::Box(0.2, 0.05, 0.03).size()[k] / 2, kTol);
  }
}

TEST(GraspGenerationTest, ConeRimApproachBisectsBottomAndSideNormals) {
  const double r = 0.06, h = 0.04;  // a flat cone: the rim grasps matter
  int rim = 0;
  for (const auto& c : GenerateGrasps(Make(model::Cone(r, h)), GenerationOptions{})) {
    if (c.rule != "cone_rim") continue;
    ++rim;
    const Eigen::Vector3d z = c.X_WH_start.linear().col(2);
    const Eigen::Vector3d r_hat(c.p_W_target.x() / r, c.p_W_target.y() / r, 0);
    const Eigen::Vector3d n_side = (h * r_hat + r * Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d n_bottom = -Eigen::Vector3d::UnitZ();
    EXPECT_NEAR((-z).dot(n_side), (-z).dot(n_bottom), kTol);  // equal angles to both faces
    EXPECT_NEAR(c.p_W_target.z(), -h / 2, kTol);
    EXPECT_NEAR(c.p_W_target.head<2>().norm(), r, kTol);
  }
  EXPECT_EQ(rim, 8);
}

TEST(GraspGenerationTest, CandidatesMoveRigidlyWithThePrimitive) {
  const auto X = SomePose();
  const auto a = GenerateGrasps(Make(model::Cone(0.05, 0.12)), GenerationOptions{});
  const auto b = GenerateGrasps(Make(model::Cone(0.05, 0.12), X), GenerationOptions{});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(testing_util::IsometryNear(X * a[i].X_WH_start, b[i].X_WH_start, kTol, kTol));
  }
}

TEST(GraspGenerationTest, DensityScalesTheCountAndParametersAreValidated) {
  const model::Primitive cyl = Make(model::Cylinder(0.04, 0.1));
  GenerationOptions coarse, fine;
  coarse.density = Density::kCoarse;
  fine.density = Density::kFine;
  const size_t n_coarse = GenerateGrasps(cyl, coarse).size();
  const size_t n_default = GenerateGrasps(cyl, GenerationOptions{}).size();
  const size_t n_fine = GenerateGrasps(cyl, fine).size();
  EXPECT_LT(n_coarse, n_default);
  EXPECT_LT(n_default, n_fine);
  GenerationOptions bad;
  bad.parallel_planes = 4;
  EXPECT_THROW_MESSAGE(GenerateGrasps(cyl, bad), "parallel_planes must be odd .* got 4");
  bad = GenerationOptions{};
  bad.rotations = 6;
  EXPECT_THROW_MESSAGE(GenerateGrasps(cyl, bad), "not a multiple of 3.*got 6");
  bad = GenerationOptions{};
  bad.flips = 3;
  EXPECT_THROW_MESSAGE(GenerateGrasps(cyl, bad), "flips .* got 3");
  EXPECT_THROW_MESSAGE(ParseDensity("medium"), "got 'medium'");
}

}  // namespace
}  // namespace planning
