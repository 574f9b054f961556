#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "hand/hand_model.h"
#include "tests/common/test_util.h"

namespace hand {
namespace {

using testing_util::CompareMatrices;

constexpr double kDeg = M_PI / 180;
constexpr double kTipTol =
    1e-4;  // 0.1 mm: the bound for positions worked out by hand
constexpr double kExactTol =
    1e-12;  // couplings and mirrors are exact up to rounding

HandModel Barrett() {
  return HandModel::Load(std::string(PRIMGRASP_DATA_DIR) + "/hands/barrett");
}

Eigen::VectorXd Dofs(double spread, double f1, double f2, double f3) {
  return (Eigen::VectorXd(4) << spread, f1, f2, f3).finished();
}

// The fingertip of one finger in the plane of that finger, from the published
// dimensions: knuckle 50 mm, proximal 70 mm lifted +5 deg, distal 55 mm bent a
// further +40 deg and coupled 1/3 to the proximal joint; the spread axis is 1
// mm below the palm face. Returns (distance out from the spread axis, height
// above the palm face).
std::pair<double, double> PlanarTip(double flex) {
  const double a1 = 5 * kDeg + flex, a2 = a1 + 40 * kDeg + flex / 3;
  return {0.050 + 0.070 * std::cos(a1) + 0.055 * std::cos(a2),
          -0.001 + 0.070 * std::sin(a1) + 0.055 * std::sin(a2)};
}

TEST(HandKinematicsTest, FingertipsAtOpenPoseMatchPublishedDimensions) {
  const HandModel hand = Barrett();
  const auto tips =
      FingertipPoints(hand, StateFromDofs(hand, Dofs(0, 0, 0, 0)));
  ASSERT_EQ(tips.size(), 3u);
  // 50 + 70 cos 5 + 55 cos 45 = 158.6245 mm out; -1 + 70 sin 5 + 55 sin 45
  // = 43.9918 mm up.
  EXPECT_TRUE(CompareMatrices(
      tips[0], Eigen::Vector3d(-0.1586245, 0.025, 0.0439918), kTipTol));
  EXPECT_TRUE(CompareMatrices(
      tips[1], Eigen::Vector3d(-0.1586245, -0.025, 0.0439918), kTipTol));
  EXPECT_TRUE(CompareMatrices(tips[2], Eigen::Vector3d(0.1586245, 0, 0.0439918),
                              kTipTol));
  // The reference quotes "about 160 mm out and 45 mm up".
  constexpr double kQuotedTol =
      2e-3;  // the reference rounds to the nearest 5 mm
  EXPECT_NEAR(tips[2].x(), 0.160, kQuotedTol);
  EXPECT_NEAR(tips[2].z(), 0.045, kQuotedTol);
}

TEST(HandKinematicsTest, FingertipsAtFullFlexionMatchPublishedDimensions) {
  const HandModel hand = Barrett();
  const double full = 144 * kDeg;
  const auto tips =
      FingertipPoints(hand, StateFromDofs(hand, Dofs(0, full, full, full)));
  // Proximal at 5 + 144 = 149 deg, distal at 149 + 40 + 48 = 237 deg:
  // 50 + 70 cos 149 + 55 cos 237 = -39.9569 mm out (past the palm centre), and
  // -1 + 70 sin 149 + 55 sin 237 = -11.0742 mm (the tips reach below the palm
  // face).
  EXPECT_TRUE(CompareMatrices(
      tips[0], Eigen::Vector3d(0.0399569, 0.025, -0.0110742), kTipTol));
  EXPECT_TRUE(CompareMatrices(
      tips[1], Eigen::Vector3d(0.0399569, -0.025, -0.0110742), kTipTol));
  EXPECT_TRUE(CompareMatrices(
      tips[2], Eigen::Vector3d(-0.0399569, 0, -0.0110742), kTipTol));
}

TEST(HandKinematicsTest, ClawPreshapesHoldTheTipsAtTheirDeepest) {
  // The support rules' claw preshapes: closing from them only lifts the tips
  // (toward the palm), so a table the tips rest on cannot block the fingers.
  const HandModel hand = Barrett();
  for (const char* name : {"cylindrical_claw", "spherical_claw"}) {
    const Eigen::VectorXd q = hand.Preshape(name);
    const double depth =
        FingertipPoints(hand, StateFromDofs(hand, q))[2].z();
    EXPECT_NEAR(depth, PlanarTip(q[3]).second, kTipTol) << name;
    for (double d : {-10.0, -5.0, 5.0, 10.0, 30.0}) {
      Eigen::VectorXd other = q;
      other.tail(3).array() += d * kDeg;
      const double z =
          FingertipPoints(hand, StateFromDofs(hand, other))[2].z();
      EXPECT_LT(z, depth) << name << " flexion " << d << " deg further";
    }
  }
  EXPECT_EQ(hand.Preshape("cylindrical_claw")[0], 0);
  EXPECT_NEAR(hand.Preshape("spherical_claw")[0], 60 * kDeg, kExactTol);
}

TEST(HandKinematicsTest, FingertipsAtHalfSpreadPointAlongY) {
  const HandModel hand = Barrett();
  const auto tips =
      FingertipPoints(hand, StateFromDofs(hand, Dofs(90 * kDeg, 0, 0, 0)));
  // Finger 1 turns 90 deg toward +y, finger 2 toward -y: 25 + 158.6245 mm from
  // the palm centre.
  EXPECT_TRUE(CompareMatrices(tips[0], Eigen::Vector3d(0, 0.1836245, 0.0439918),
                              kTipTol));
  EXPECT_TRUE(CompareMatrices(
      tips[1], Eigen::Vector3d(0, -0.1836245, 0.0439918), kTipTol));
  EXPECT_TRUE(CompareMatrices(tips[2], Eigen::Vector3d(0.1586245, 0, 0.0439918),
                              kTipTol));
}

TEST(HandKinematicsTest,
     FingertipsFollowThePlanarChainAtEverySpreadAndFlexion) {
  const HandModel hand = Barrett();
  for (double s : {0.0, 10.0, 60.0, 120.0, 180.0}) {
    for (double f : {0.0, 30.0, 77.0, 110.0, 144.0}) {
      const double f3 = 144 - f;  // the thumb at another flexion
      const auto tips = FingertipPoints(
          hand,
          StateFromDofs(hand, Dofs(s * kDeg, f * kDeg, f * kDeg, f3 * kDeg)));
      const auto [r, z] = PlanarTip(f * kDeg);
      const auto [r3, z3] = PlanarTip(f3 * kDeg);
      const double a1 = M_PI - s * kDeg,
                   a2 = M_PI + s * kDeg;  // finger directions in the palm
      EXPECT_TRUE(CompareMatrices(
          tips[0],
          Eigen::Vector3d(r * std::cos(a1), 0.025 + r * std::sin(a1), z),
          kTipTol))
          << "spread " << s << " flex " << f;
      EXPECT_TRUE(CompareMatrices(
          tips[1],
          Eigen::Vector3d(r * std::cos(a2), -0.025 + r * std::sin(a2), z),
          kTipTol))
          << "spread " << s << " flex " << f;
      EXPECT_TRUE(CompareMatrices(tips[2], Eigen::Vector3d(r3, 0, z3), kTipTol))
          << "flex " << f3;
    }
  }
}

TEST(HandKinematicsTest, SphericalPreshapePutsFingersAt120Degrees) {
  const HandModel hand = Barrett();
  const auto X_HL =
      LinkPoses(hand, StateFromDofs(hand, hand.Preshape("spherical")));
  std::vector<double> angles;
  for (const char* k : {"f1_knuckle", "f2_knuckle", "f3_knuckle"}) {
    const Eigen::Vector3d x = X_HL[hand.LinkIndex(k)].linear().col(0);
    angles.push_back(std::atan2(x.y(), x.x()));
  }
  EXPECT_NEAR(angles[0], 120 * kDeg, kExactTol);
  EXPECT_NEAR(angles[1], -120 * kDeg, kExactTol);
  EXPECT_NEAR(angles[2], 0, kExactTol);
}

TEST(HandKinematicsTest, DistalJointFollowsProximalAtOneThird) {
  const HandModel hand = Barrett();
  for (double f : {0.0, 0.3, 1.0, 2.0, 144 * kDeg}) {
    const HandState s = StateFromDofs(hand, Dofs(0.5, f, f / 2, f / 4));
    for (const auto& finger : hand.fingers()) {
      EXPECT_NEAR(finger.distal_ratio, 1.0 / 3, kExactTol);
      EXPECT_NEAR(s.q[finger.distal_joint], s.q[finger.proximal_joint] / 3,
                  kExactTol)
          << finger.name << " at " << f;
    }
  }
}

TEST(HandKinematicsTest, StateFromDofsClampsToLimitsAndAppliesMimics) {
  const HandModel hand = Barrett();
  const HandState s = StateFromDofs(hand, Dofs(4.0, 3.0, -1.0, 0.6));
  EXPECT_NEAR(s.q[hand.JointIndex("f1_spread")], M_PI, kExactTol);
  EXPECT_NEAR(s.q[hand.JointIndex("f2_spread")], M_PI, kExactTol);
  EXPECT_NEAR(s.q[hand.JointIndex("f1_proximal")], 144 * kDeg, kExactTol);
  EXPECT_NEAR(s.q[hand.JointIndex("f1_distal")], 48 * kDeg, kExactTol);
  EXPECT_EQ(s.q[hand.JointIndex("f2_proximal")], 0);
  EXPECT_EQ(s.q[hand.JointIndex("f2_distal")], 0);
  EXPECT_NEAR(s.q[hand.JointIndex("f3_distal")], 0.2, kExactTol);
  EXPECT_EQ(s.q[hand.JointIndex("f3_mount")], 0);
}

TEST(HandKinematicsTest, StateFromDofsRejectsWrongSizeAndNonFinite) {
  const HandModel hand = Barrett();
  EXPECT_THROW_MESSAGE(
      StateFromDofs(hand, Eigen::VectorXd::Zero(3)),
      "has 4 DOFs \\(spread, f1_flex, f2_flex, f3_flex\\); got 3");
  EXPECT_THROW_MESSAGE(StateFromDofs(hand, Dofs(0, NAN, 0, 0)),
                       "DOF 'f1_flex' must be finite");
  HandState bad{Eigen::VectorXd::Zero(4)};
  EXPECT_THROW_MESSAGE(LinkPoses(hand, bad),
                       "has 4 joint values; hand 'barrett_bh8' has 9");
}

TEST(HandKinematicsTest, Fingers1And2MirrorEachOther) {
  const HandModel hand = Barrett();
  const Eigen::Matrix3d M =
      Eigen::Vector3d(1, -1, 1).asDiagonal();  // reflection y -> -y
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> spread(0, M_PI), flex(0, 144 * kDeg);
  for (int trial = 0; trial < 20; ++trial) {
    const double f = flex(rng);
    const HandState s = StateFromDofs(hand, Dofs(spread(rng), f, f, flex(rng)));
    const auto X_HL = LinkPoses(hand, s);
    for (const char* part : {"_knuckle", "_proximal_link", "_distal_link"}) {
      const auto& X1 = X_HL[hand.LinkIndex(std::string("f1") + part)];
      const auto& X2 = X_HL[hand.LinkIndex(std::string("f2") + part)];
      EXPECT_TRUE(
          CompareMatrices(X2.translation(), M * X1.translation(), kExactTol))
          << part;
      EXPECT_TRUE(CompareMatrices(X2.linear(), M * X1.linear() * M, kExactTol))
          << part;
    }
    const auto tips = FingertipPoints(hand, s);
    EXPECT_TRUE(CompareMatrices(tips[1], M * tips[0], kExactTol));
  }
}

TEST(HandKinematicsTest, LinkPosesClampEachJointAndKeepBreakawayState) {
  const HandModel hand = Barrett();
  const int prox = hand.JointIndex("f3_proximal"),
            dist = hand.JointIndex("f3_distal");
  const int prox_link = hand.LinkIndex("f3_proximal_link"),
            tip_link = hand.LinkIndex("f3_distal_link");
  HandState blocked = StateFromDofs(hand, Dofs(0, 0, 0, 0.8));
  const auto X_before = LinkPoses(hand, blocked);
  // Breakaway: the proximal joint stays, the distal joint keeps closing on its
  // own.
  blocked.q[dist] = 0.7;
  const auto X_after = LinkPoses(hand, blocked);
  EXPECT_TRUE(testing_util::IsometryNear(X_after[prox_link],
                                         X_before[prox_link], 0, 0));
  const double turned =
      Eigen::AngleAxisd(X_before[tip_link].linear().transpose() *
                        X_after[tip_link].linear())
          .angle();
  EXPECT_NEAR(turned, 0.7 - 0.8 / 3, kExactTol);
  // Beyond the limit, the distal joint stays at its limit (48 deg).
  HandState beyond = blocked;
  beyond.q[dist] = 5.0;
  HandState at_limit = blocked;
  at_limit.q[dist] = 48 * kDeg;
  EXPECT_TRUE(testing_util::IsometryNear(LinkPoses(hand, beyond)[tip_link],
                                         LinkPoses(hand, at_limit)[tip_link],
                                         kExactTol, kExactTol));
  EXPECT_EQ(blocked.q[prox], 0.8);
}

TEST(HandKinematicsTest, JointTransformComposesLinkPosesBitForBit) {
  // A finger's chain posed from its base link with JointTransform is LinkPoses's
  // pose exactly, at joint values inside and beyond the limits.
  const HandModel hand = Barrett();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> q(-1.0, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    HandState s = StateFromDofs(hand, Dofs(0, 0, 0, 0));
    for (int j = 0; j < s.q.size(); ++j) s.q[j] = q(rng);
    const auto X_HL = LinkPoses(hand, s);
    for (size_t l = 1; l < hand.links().size(); ++l) {
      const Joint& joint = hand.joints()[hand.links()[l].parent_joint];
      const Eigen::Isometry3d X = X_HL[joint.parent_link] *
                                  JointTransform(joint, s.q[hand.links()[l].parent_joint]);
      EXPECT_TRUE(X.matrix() == X_HL[l].matrix()) << hand.links()[l].name;
    }
  }
}

TEST(HandKinematicsTest, PrecisionTipTipsMeetNearThePalmAxis) {
  const HandModel hand = Barrett();
  const auto tips = FingertipPoints(
      hand, StateFromDofs(hand, hand.Preshape("precision_tip")));
  // Each tip 12 mm from the palm's y-z plane, fingers 1, 2 on -x and the thumb
  // on +x.
  EXPECT_NEAR(tips[0].x(), -0.012, kTipTol);
  EXPECT_NEAR(tips[1].x(), -0.012, kTipTol);
  EXPECT_NEAR(tips[2].x(), 0.012, kTipTol);
  EXPECT_NEAR(tips[0].z(), tips[2].z(), kExactTol);
}

TEST(HandKinematicsTest, CollisionMeshesHaveThePublishedDimensions) {
  const HandModel hand = Barrett();
  constexpr double kFacetTol =
      1e-9;  // box corners and cylinder rims are exact vertices
  const auto palm = hand.links()[hand.LinkIndex("palm")].collision_L.Bounds();
  EXPECT_TRUE(CompareMatrices(
      palm.min(), Eigen::Vector3d(-0.0445, -0.0445, -0.083), kFacetTol));
  EXPECT_TRUE(CompareMatrices(palm.max(), Eigen::Vector3d(0.0445, 0.0445, 0),
                              kFacetTol));
  const auto prox =
      hand.links()[hand.LinkIndex("f1_proximal_link")].collision_L.Bounds();
  // The hub at the joint has radius 5 mm.
  EXPECT_TRUE(CompareMatrices(
      prox.min(), Eigen::Vector3d(-0.005, -0.0135, -0.0095), kFacetTol));
  EXPECT_TRUE(CompareMatrices(
      prox.max(), Eigen::Vector3d(0.0795, 0.0135, 0.0095), kFacetTol));
  const auto dist =
      hand.links()[hand.LinkIndex("f1_distal_link")].collision_L.Bounds();
  EXPECT_NEAR(dist.max().x(), 0.057, kFacetTol);  // the shell reaches 57 mm
  EXPECT_NEAR(dist.max().y() - dist.min().y(), 0.020, kFacetTol);
  EXPECT_NEAR(dist.max().z() - dist.min().z(), 0.023, kFacetTol);
  for (const auto& link : hand.links()) {
    EXPECT_FALSE(link.convex_pieces_L.empty()) << link.name;
    size_t triangles = 0;
    for (const auto& piece : link.convex_pieces_L)
      triangles += piece.triangles.size();
    EXPECT_EQ(triangles, link.collision_L.triangles.size()) << link.name;
  }
}

// --- Overlap between links, with FCL on the convex pieces.

std::vector<std::shared_ptr<fcl::Convexd>> Convexes(const Link& link) {
  std::vector<std::shared_ptr<fcl::Convexd>> out;
  for (const auto& piece : link.convex_pieces_L) {
    auto vertices =
        std::make_shared<std::vector<Eigen::Vector3d>>(piece.vertices);
    auto faces = std::make_shared<std::vector<int>>();
    for (const auto& t : piece.triangles)
      faces->insert(faces->end(), {3, t[0], t[1], t[2]});
    out.push_back(std::make_shared<fcl::Convexd>(
        vertices, static_cast<int>(piece.triangles.size()), faces));
  }
  return out;
}

// Pairs of links that are not parent and child and whose collision geometry
// overlaps.
std::vector<std::string> OverlappingPairs(const HandModel& hand,
                                          const HandState& state) {
  const auto X_HL = LinkPoses(hand, state);
  std::vector<std::vector<std::shared_ptr<fcl::Convexd>>> shapes;
  for (const auto& link : hand.links()) shapes.push_back(Convexes(link));
  auto adjacent = [&](size_t a, size_t b) {
    for (const auto& j : hand.joints()) {
      if ((j.parent_link == static_cast<int>(a) &&
           j.child_link == static_cast<int>(b)) ||
          (j.parent_link == static_cast<int>(b) &&
           j.child_link == static_cast<int>(a))) {
        return true;
      }
    }
    return false;
  };
  std::vector<std::string> pairs;
  for (size_t a = 0; a < shapes.size(); ++a) {
    for (size_t b = a + 1; b < shapes.size(); ++b) {
      if (adjacent(a, b)) continue;
      bool hit = false;
      for (const auto& sa : shapes[a]) {
        for (const auto& sb : shapes[b]) {
          fcl::CollisionRequestd request;
          fcl::CollisionResultd result;
          fcl::collide(sa.get(), X_HL[a], sb.get(), X_HL[b], request, result);
          hit = hit || result.isCollision();
        }
      }
      if (hit)
        pairs.push_back(hand.links()[a].name + "/" + hand.links()[b].name);
    }
  }
  return pairs;
}

TEST(HandCollisionTest, NoTwoLinksOverlapAtTheOpenPose) {
  const HandModel hand = Barrett();
  EXPECT_EQ(OverlappingPairs(hand, StateFromDofs(hand, Dofs(0, 0, 0, 0))),
            std::vector<std::string>{});
}

TEST(HandCollisionTest, NoTwoLinksOverlapAtAnyPreshape) {
  const HandModel hand = Barrett();
  for (const auto& [name, dofs] : hand.preshapes()) {
    EXPECT_EQ(OverlappingPairs(hand, StateFromDofs(hand, dofs)),
              std::vector<std::string>{})
        << name;
  }
}

TEST(HandCollisionTest, FingersClearThePalmWhileFlexingTo100Degrees) {
  // Beyond about 110 deg the proximal links' inner faces dip into the
  // simplified palm cylinder. (Fingers may meet each other when they close
  // spread: that is real.)
  const HandModel hand = Barrett();
  for (double s = 0; s <= 180; s += 15) {
    for (double f = 0; f <= 100; f += 5) {
      std::vector<std::string> palm;
      for (const auto& p : OverlappingPairs(
               hand, StateFromDofs(
                         hand, Dofs(s * kDeg, f * kDeg, f * kDeg, f * kDeg)))) {
        if (p.rfind("palm/", 0) == 0) palm.push_back(p);
      }
      EXPECT_EQ(palm, std::vector<std::string>{})
          << "spread " << s << " flex " << f;
    }
  }
}

TEST(HandCollisionTest, FingersPassEachOtherWhenClosingUnspread) {
  // At spread 0 fingers 1 and 2 close beside the thumb, not into it.
  const HandModel hand = Barrett();
  for (double f = 0; f <= 100; f += 5) {
    EXPECT_EQ(
        OverlappingPairs(
            hand, StateFromDofs(hand, Dofs(0, f * kDeg, f * kDeg, f * kDeg))),
        std::vector<std::string>{})
        << "flex " << f;
  }
}

TEST(HandCollisionTest, OverlapCheckSeesDistalLinksInThePalmAtFullFlexion) {
  // With nothing to stop them, fully flexed fingers reach into the palm body
  // (tips 11 mm below the palm face): the check above must be able to see such
  // overlaps.
  const HandModel hand = Barrett();
  const double full = 144 * kDeg;
  const auto pairs =
      OverlappingPairs(hand, StateFromDofs(hand, Dofs(0, full, full, full)));
  EXPECT_NE(std::find(pairs.begin(), pairs.end(), "palm/f3_distal_link"),
            pairs.end());
}

TEST(HandMeshTest, PosedMeshHoldsEveryLinkInItsColour) {
  const HandModel hand = Barrett();
  const HandState s = StateFromDofs(hand, hand.Preshape("spherical"));
  const model::TriangleMesh mesh = PosedHandMesh(hand, s);
  mesh.Validate("posed hand");
  size_t vertices = 0, triangles = 0;
  for (const auto& l : hand.links()) {
    vertices += l.collision_L.vertices.size();
    triangles += l.collision_L.triangles.size();
  }
  EXPECT_EQ(mesh.vertices.size(), vertices);
  EXPECT_EQ(mesh.triangles.size(), triangles);
  ASSERT_EQ(mesh.colors.size(), vertices);
  // The first vertex of each link: all colours distinct.
  std::vector<std::array<std::uint8_t, 3>> firsts;
  size_t offset = 0;
  for (const auto& l : hand.links()) {
    firsts.push_back(mesh.colors[offset]);
    offset += l.collision_L.vertices.size();
  }
  for (size_t a = 0; a < firsts.size(); ++a) {
    for (size_t b = a + 1; b < firsts.size(); ++b)
      EXPECT_NE(firsts[a], firsts[b]) << a << " " << b;
  }
  // The mesh is the links posed by LinkPoses: the first palm vertex is unmoved.
  EXPECT_TRUE(CompareMatrices(mesh.vertices[0],
                              hand.links()[0].collision_L.vertices[0], 0));
}

}  // namespace
}  // namespace hand
