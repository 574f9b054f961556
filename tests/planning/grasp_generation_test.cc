#include "planning/grasp_generation.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "model/mesh.h"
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

// An object resting on a tilted table: primitive `shape` turned by R_TP in the table frame T,
// lowest point on the table top. Returns the primitive and the table's plane in W.
std::pair<model::Primitive, SupportPlane> OnTable(const model::Shape& shape,
                                                  const Eigen::Matrix3d& R_TP) {
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, -1, 0.3).normalized()).toRotationMatrix();
  X_WT.translation() = Eigen::Vector3d(0.1, -0.2, 0.8);
  Eigen::Isometry3d X_TP = Eigen::Isometry3d::Identity();
  X_TP.linear() = R_TP;
  // Lowest point: the tessellated shape's lowest vertex along z_T.
  double low = 0;
  for (const auto& v : model::Tessellate(shape, 64).vertices) low = std::min(low, (R_TP * v).z());
  X_TP.translation() = Eigen::Vector3d(0.02, 0.01, -low);
  SupportPlane s;
  s.p_W = X_WT.translation();
  s.nhat_W = X_WT.linear().col(2);
  return {model::Primitive{"p", shape, X_WT * X_TP, std::nullopt, std::nullopt}, s};
}

TEST(GraspGenerationTest, WithASupportNoStartComesFromBelowTheTable) {
  const Eigen::Matrix3d lying = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d upright = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d askew = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix();
  const double max_climb = std::sin(10 * M_PI / 180);
  for (const model::Shape& s : {model::Shape(model::Sphere(0.04)), model::Shape(model::Cylinder(0.03, 0.14)),
                                model::Shape(model::Cone(0.04, 0.12)), model::Shape(model::Box(0.15, 0.05, 0.04))}) {
    for (const Eigen::Matrix3d& R : {lying, upright, askew}) {
      const auto [primitive, table] = OnTable(s, R);
      GenerationOptions paper, on_table;
      on_table.support = table;
      const auto all = GenerateGrasps(primitive, paper);
      const auto kept = GenerateGrasps(primitive, on_table);
      int paper_kept = 0, support_rules = 0, from_below = 0;
      for (const auto& c : all) {
        const double climb = c.X_WH_start.linear().col(2).dot(table.nhat_W);
        from_below += climb > max_climb || (c.X_WH_start.translation() - table.p_W).dot(table.nhat_W) < 0;
      }
      for (const auto& c : kept) {
        const Eigen::Vector3d z = c.X_WH_start.linear().col(2);
        EXPECT_LE(z.dot(table.nhat_W), max_climb) << c.rule << " " << model::ToString(s);
        EXPECT_GE((c.X_WH_start.translation() - table.p_W).dot(table.nhat_W), 0) << c.rule;
        if (c.rule == "support_end" || c.rule == "support_neck" || c.rule == "support_side") {
          ++support_rules;  // from the side: their own tests below
        } else if (c.rule.rfind("support_", 0) == 0) {
          ++support_rules;
          // From above: straight down, or leaning 25 degrees.
          EXPECT_LE(z.dot(table.nhat_W), -std::cos(25 * M_PI / 180) + kTol) << c.rule;
          EXPECT_TRUE(c.preshape == "cylindrical_claw" || c.preshape == "spherical_claw");
          EXPECT_TRUE(testing_util::CompareMatrices(
              c.X_WH_start.translation() + on_table.support_standoff * z, c.p_W_target, kTol));
        } else {
          ++paper_kept;
        }
      }
      // The paper's candidates that stay are exactly those not from below, in their order.
      EXPECT_EQ(paper_kept + from_below, static_cast<int>(all.size())) << model::ToString(s);
      EXPECT_GT(from_below, 0) << model::ToString(s);
      EXPECT_GT(support_rules, 0);
    }
  }
}

TEST(GraspGenerationTest, SupportRulesTiltOnlyForPrimitivesLongerThanWide) {
  const Eigen::Matrix3d lying = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  auto count_tilted = [](const model::Primitive& p, const SupportPlane& table) {
    GenerationOptions o;
    o.support = table;
    int tilted = 0;
    for (const auto& c : GenerateGrasps(p, o)) tilted += c.rule == "support_tilted";
    return tilted;
  };
  const auto [lying_can, t1] = OnTable(model::Cylinder(0.03, 0.14), lying);
  const auto [upright_can, t2] = OnTable(model::Cylinder(0.03, 0.14), Eigen::Matrix3d::Identity());
  const auto [ball, t3] = OnTable(model::Sphere(0.04), Eigen::Matrix3d::Identity());
  EXPECT_GT(count_tilted(lying_can, t1), 0);
  EXPECT_EQ(count_tilted(upright_can, t2), 0);
  EXPECT_EQ(count_tilted(ball, t3), 0);
  // The tilted wraps keep the thumb across the can's axis: they wrap around it.
  GenerationOptions o;
  o.support = t1;
  const Eigen::Vector3d axis = lying_can.X_WP.linear().col(2);
  for (const auto& c : GenerateGrasps(lying_can, o)) {
    if (c.rule == "support_tilted") {
      EXPECT_NEAR(c.X_WH_start.linear().col(0).dot(axis), 0, kTol);
    }
  }
}

TEST(GraspGenerationTest, SupportEndPutsThePalmOnALyingConesBaseWithTheHandAboveTheTable) {
  const Eigen::Matrix3d lying = Eigen::AngleAxisd(M_PI / 2 + 0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // Stand-in hand points: the palm (a disc of radius 45 mm) and fingers 40 mm in front, 60 mm out.
  std::vector<Eigen::Vector3d> hand_H;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * M_PI * k / 16;
    hand_H.emplace_back(0.045 * std::cos(a), 0.045 * std::sin(a), 0);
    hand_H.emplace_back(0.06 * std::cos(a), 0.06 * std::sin(a), 0.04);
  }
  for (const model::Shape& shape : {model::Shape(model::Cone(0.03, 0.12)), model::Shape(model::Cylinder(0.03, 0.12))}) {
    const auto [primitive, table] = OnTable(shape, lying);
    GenerationOptions o;
    o.support = table;
    o.preshape_points_H = {{"cylindrical", hand_H}, {"cylindrical_claw", hand_H}};
    const Eigen::Vector3d a = primitive.X_WP.linear().col(2);
    const bool cone = std::holds_alternative<model::Cone>(shape);
    const double h = 0.12;
    int ends = 0;
    std::map<int, int> per_face;  // +1: the face at +h/2, -1: at -h/2
    for (const auto& c : GenerateGrasps(primitive, o)) {
      if (c.rule != "support_end") continue;
      ++ends;
      const Eigen::Matrix3d R = c.X_WH_start.linear();
      // Along the axis, into an end face; never climbing more than 10 degrees.
      const double along = R.col(2).dot(a);
      EXPECT_NEAR(std::abs(along), 1, kTol);
      EXPECT_LE(R.col(2).dot(table.nhat_W), std::sin(10 * M_PI / 180) + kTol);
      const int face = along > 0 ? -1 : 1;
      ++per_face[face];
      // The target lies in that face's plane, within the face's radius plus the palm's.
      const Eigen::Vector3d centre = primitive.X_WP * Eigen::Vector3d(0, 0, face * h / 2);
      EXPECT_NEAR((c.p_W_target - centre).dot(a), 0, kTol);
      EXPECT_LT((c.p_W_target - centre).norm(), 0.03 + 0.045);
      // The thumb is horizontal, and the hand with its palm on the target clears the table by 1 cm.
      EXPECT_NEAR(R.col(0).dot(table.nhat_W), 0, kTol);
      double low = 1e9;
      for (const auto& v : hand_H) low = std::min(low, (c.p_W_target + R * v - table.p_W).dot(table.nhat_W));
      EXPECT_GE(low, 0.01 - 1e-9) << c.preshape;
      EXPECT_TRUE(c.preshape == "cylindrical" || c.preshape == "cylindrical_claw");
    }
    // A cone's base only (its apex has no face); both ends of a cylinder, unless one climbs.
    if (cone) {
      EXPECT_EQ(ends, 4);
      EXPECT_EQ(per_face[-1], 4);
    } else {
      EXPECT_EQ(ends, 4 * static_cast<int>(per_face.size()));
      EXPECT_GE(per_face.size(), 1u);
    }
  }
}

TEST(GraspGenerationTest, SupportNeckWrapsAnUprightCylinderAboveItsLowerEnd) {
  const auto [neck, table] = OnTable(model::Cylinder(0.015, 0.06), Eigen::Matrix3d::Identity());
  const auto [lying, table2] = OnTable(model::Cylinder(0.015, 0.06), Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix());
  GenerationOptions o;
  o.support = table;
  const Eigen::Vector3d a = neck.X_WP.linear().col(2);
  int wraps = 0, lower = 0;
  for (const auto& c : GenerateGrasps(neck, o)) {
    if (c.rule != "support_neck") continue;
    ++wraps;
    const Eigen::Matrix3d R = c.X_WH_start.linear();
    EXPECT_EQ(c.preshape, "cylindrical");
    // Aimed at the side: the palm's centre 45 + 10 mm above the lower end, clipped to 5 mm below
    // the upper one (25 mm above the centre), or 1 cm lower.
    EXPECT_NEAR(LineDistance(c.p_W_target, neck.X_WP.translation(), a), 0.015, kTol);
    const double t = (c.p_W_target - neck.X_WP.translation()).dot(a);
    EXPECT_TRUE(std::abs(t - 0.025) < kTol || std::abs(t - 0.015) < kTol) << t;
    lower += t < 0.02;
    // Level, toward the axis, the thumb horizontal.
    EXPECT_NEAR(R.col(2).dot(table.nhat_W), 0, kTol);
    EXPECT_NEAR(LineDistance(c.p_W_target + 0.1 * R.col(2), neck.X_WP.translation(), a), 0.085, kTol);
    EXPECT_NEAR(R.col(0).dot(table.nhat_W), 0, kTol);
  }
  EXPECT_EQ(wraps, 16);
  EXPECT_EQ(lower, 8);
  GenerationOptions o2;
  o2.support = table2;
  for (const auto& c : GenerateGrasps(lying, o2)) EXPECT_NE(c.rule, "support_neck");
}

TEST(GraspGenerationTest, SupportNeckWrapsWhatStandsOnItsObjectButNotAHandleBesideIt) {
  // On the table z = 0: a cone body, a box 'neck' on its top, a box 'handle' beside it (both
  // raised off the table; neither is upright round, so only standing on the body counts).
  GenerationOptions o;
  o.support = SupportPlane{};
  const model::Primitive body = Make(model::Cone(0.04, 0.15), model::MakePose(Eigen::Vector3d(0, 0, 0.075), {0, 0, 0, 1}));
  const model::Primitive neck = Make(model::Box(0.03, 0.03, 0.05), model::MakePose(Eigen::Vector3d(0, 0, 0.16), {0, 0, 0, 1}));
  const model::Primitive handle = Make(model::Box(0.02, 0.01, 0.06), model::MakePose(Eigen::Vector3d(0.07, 0, 0.07), {0, 0, 0, 1}));
  auto necks = [&](const model::Primitive& p, std::vector<model::Primitive> siblings) {
    o.siblings = std::move(siblings);
    int count = 0;
    for (const auto& c : GenerateGrasps(p, o)) count += c.rule == "support_neck";
    return count;
  };
  EXPECT_EQ(necks(neck, {body, handle}), 16);
  EXPECT_EQ(necks(neck, {}), 0);  // alone it is a box floating above the table
  EXPECT_EQ(necks(handle, {body, neck}), 0);
  // An upright cone gets them when it is short (the palm's centre 55 mm above its lower end is
  // above its middle); the 15 cm body does not (its middle is the paper's).
  EXPECT_EQ(necks(body, {neck, handle}), 0);
  const model::Primitive stub = Make(model::Cone(0.04, 0.06), model::MakePose(Eigen::Vector3d(0.3, 0, 0.03), {0, 0, 0, 1}));
  EXPECT_EQ(necks(stub, {}), 16);
}

TEST(GraspGenerationTest, SupportSideWrapsABallOrBoxLevelWithThePalmClearOfTheTable) {
  GenerationOptions o;
  o.support = SupportPlane{};
  o.palm_radius = 0.045;
  // On the table z = 0. A 12 cm ball: at its equator (60 mm), and 1 cm higher; a 6 cm one: the
  // palm's centre 45 + 10 mm up, no higher (5 mm below its top is 55 mm).
  const auto heights = [&](const model::Primitive& p) {
    std::vector<double> out;
    for (const auto& c : GenerateGrasps(p, o)) {
      if (c.rule != "support_side") continue;
      const Eigen::Matrix3d R = c.X_WH_start.linear();
      EXPECT_EQ(c.preshape, "cylindrical");
      EXPECT_NEAR(R.col(2).dot(o.support->nhat_W), 0, kTol);  // level
      EXPECT_NEAR(R.col(0).dot(o.support->nhat_W), 0, kTol);  // thumb horizontal
      out.push_back(c.p_W_target.z());
    }
    return out;
  };
  const auto big = heights(
      Make(model::Sphere(0.06), model::MakePose(Eigen::Vector3d(0, 0, 0.06), {0, 0, 0, 1})));
  ASSERT_EQ(big.size(), 8u);
  for (size_t k = 0; k < big.size(); ++k) EXPECT_NEAR(big[k], k % 2 ? 0.07 : 0.06, kTol);
  const auto small = heights(
      Make(model::Sphere(0.03), model::MakePose(Eigen::Vector3d(0, 0, 0.03), {0, 0, 0, 1})));
  ASSERT_EQ(small.size(), 4u);
  for (double z : small) EXPECT_NEAR(z, 0.055, kTol);
  // A carton lying flat: toward its four faces, 55 mm up (5 mm below its 6 cm top).
  const auto carton = heights(Make(model::Box(0.15, 0.2, 0.06),
                                   model::MakePose(Eigen::Vector3d(0, 0, 0.03), {0, 0, 0, 1})));
  EXPECT_EQ(carton.size(), 4u);
  // Not for what does not rest on the table.
  EXPECT_TRUE(
      heights(Make(model::Sphere(0.03), model::MakePose(Eigen::Vector3d(0, 0, 0.1), {0, 0, 0, 1})))
          .empty());
}

TEST(GraspGenerationTest, ABadSupportPlaneIsRejected) {
  GenerationOptions o;
  o.support = SupportPlane{};
  o.support->nhat_W = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW_MESSAGE(GenerateGrasps(Make(model::Sphere(0.04)), o), "nhat_W must be a unit vector");
  o.support->nhat_W = Eigen::Vector3d::UnitZ();
  o.support->p_W.x() = NAN;
  EXPECT_THROW_MESSAGE(GenerateGrasps(Make(model::Sphere(0.04)), o), "p_W must be finite");
  o.support->p_W.x() = 0;
  o.support_standoff = 0;
  EXPECT_THROW_MESSAGE(GenerateGrasps(Make(model::Sphere(0.04)), o), "support_standoff must be");
  o.support_standoff = 0.14;
  o.palm_radius = -1;
  EXPECT_THROW_MESSAGE(GenerateGrasps(Make(model::Sphere(0.04)), o), "palm_radius must be");
}

}  // namespace
}  // namespace planning
