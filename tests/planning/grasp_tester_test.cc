#include "planning/grasp_tester.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <random>

#include "model/pose.h"
#include "model/scene.h"
#include "planning/fcl_mesh.h"
#include "planning/planner.h"
#include "tests/common/test_util.h"
#include "tests/planning/barrett.h"

namespace planning {
namespace {

GraspScene CylinderScene(double radius, double height) {
  GraspScene s;
  s.object_W = model::Tessellate(model::Cylinder(radius, height), 64);
  s.object_material = "plastic";
  s.center_W = Eigen::Vector3d::Zero();
  s.torque_scale = std::hypot(radius, height / 2);
  return s;
}

// A wrap grasp of an upright cylinder: approach along -x toward the axis, thumb along +y.
GraspCandidate SideCandidate(double radius, double standoff) {
  GraspCandidate c;
  c.primitive = "body";
  c.rule = "cylinder_side";
  c.preshape = "cylindrical";
  c.X_WH_start.linear() =
      model::RotationFromZX(Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0));
  c.p_W_target = Eigen::Vector3d(radius, 0, 0);
  c.X_WH_start.translation() = c.p_W_target + Eigen::Vector3d(standoff, 0, 0);
  return c;
}

bool Penetrates(const hand::HandModel& hand, const GraspResult& r,
                const model::TriangleMesh& mesh) {
  auto make = [](const model::TriangleMesh& m) { return MeshBvh<fcl::OBBRSSd>(m); };
  const auto object = make(mesh);
  const auto X_HL = hand::LinkPoses(hand, r.closed);
  for (size_t l = 0; l < hand.links().size(); ++l) {
    if (hand.links()[l].collision_L.empty()) continue;
    const auto link = make(hand.links()[l].collision_L);
    fcl::CollisionResultd res;
    fcl::collide(link.get(), r.X_WH * X_HL[l], object.get(), Eigen::Isometry3d::Identity(),
                 fcl::CollisionRequestd(), res);
    if (res.isCollision()) return true;
  }
  return false;
}

TEST(MeshBvhPairTest, GivesTheTreesFclBuildsNodeForNode) {
  std::mt19937 rng(5);
  std::normal_distribution<double> jitter(0, 0.002);
  model::TriangleMesh bumpy = model::Tessellate(model::Sphere(0.05), 48);
  for (auto& v : bumpy.vertices) v += Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
  for (const model::TriangleMesh& mesh :
       {model::Tessellate(model::Cylinder(0.03, 0.1), 64),
        model::Tessellate(model::Box(0.1, 0.05, 0.02), 16), bumpy}) {
    const MeshBvhs pair = MeshBvhPair(mesh);
    const auto obb = MeshBvh<fcl::OBBd>(mesh);
    const auto obbrss = MeshBvh<fcl::OBBRSSd>(mesh);
    ASSERT_GT(obb->getNumBVs(), 20);
    ASSERT_EQ(pair.obb->getNumBVs(), obb->getNumBVs());
    ASSERT_EQ(pair.obbrss->getNumBVs(), obbrss->getNumBVs());
    for (int i = 0; i < obb->getNumBVs(); ++i) {
      const auto& a = pair.obb->getBV(i);
      const auto& b = obb->getBV(i);
      ASSERT_EQ(a.first_child, b.first_child) << i;
      ASSERT_EQ(a.first_primitive, b.first_primitive) << i;
      ASSERT_EQ(a.num_primitives, b.num_primitives) << i;
      ASSERT_EQ(a.bv.To, b.bv.To) << i;  // bit for bit
      ASSERT_EQ(a.bv.axis, b.bv.axis) << i;
      ASSERT_EQ(a.bv.extent, b.bv.extent) << i;
      const auto& c = pair.obbrss->getBV(i);
      const auto& d = obbrss->getBV(i);
      ASSERT_EQ(c.first_child, d.first_child) << i;
      ASSERT_EQ(c.bv.obb.To, d.bv.obb.To) << i;
      ASSERT_EQ(c.bv.rss.To, d.bv.rss.To) << i;
      ASSERT_EQ(c.bv.rss.r, d.bv.rss.r) << i;
    }
  }
  EXPECT_EQ(MeshBvhPair(model::TriangleMesh{}).obb, nullptr);
}

TEST(GraspTesterTest, WrapGraspOfACylinderStopsAtContactAndHasForceClosure) {
  constexpr double kRadius = 0.035, kHeight = 0.15;
  const GraspTester tester(Barrett(), CylinderScene(kRadius, kHeight), TesterOptions{});
  const GraspResult r = tester.Test(SideCandidate(kRadius, 0.09));
  ASSERT_EQ(r.outcome, Outcome::kEvaluated);
  EXPECT_TRUE(r.quality.force_closure) << r.quality.reason;
  EXPECT_GT(r.quality.epsilon, 0.0);
  // The approach stopped on first contact, within the contact tolerance of the surface: the palm
  // (or a finger) touches; nothing passed through the object.
  EXPECT_FALSE(Penetrates(Barrett(), r, tester.scene().object_W));
  EXPECT_GE(r.contacts.size(), 3u);
  bool thumb = false, finger = false;
  for (const auto& c : r.contacts) {
    thumb = thumb || c.link.rfind("f3", 0) == 0;
    finger = finger || c.link.rfind("f1", 0) == 0 || c.link.rfind("f2", 0) == 0;
    // Contacts lie on the cylinder, normals point into it (toward the axis).
    const Eigen::Vector2d radial = c.contact.p_W.head<2>();
    EXPECT_NEAR(radial.norm(), kRadius, 1e-3);  // tessellation: chord error 0.04 mm
    EXPECT_LT(c.contact.nhat_W.head<2>().dot(radial), 0.0);
    EXPECT_NEAR(c.contact.friction, 0.3, 1e-12);  // plastic on plastic
  }
  EXPECT_TRUE(thumb && finger);
}

TEST(GraspTesterTest, StartInsideTheObjectIsDiscarded) {
  const GraspTester tester(Barrett(), CylinderScene(0.035, 0.15), TesterOptions{});
  const GraspResult r = tester.Test(SideCandidate(0.035, 0.0));
  EXPECT_EQ(r.outcome, Outcome::kCollisionAtStart);
}

// The object's trees built on two threads test a grasp exactly as those built on one.
TEST(GraspTesterTest, TreesBuiltOnTwoThreadsGiveTheSameResultAndZeroThreadsIsRefused) {
  TesterOptions two;
  two.threads = 2;
  const GraspTester a(Barrett(), CylinderScene(0.035, 0.15), TesterOptions{});
  const GraspTester b(Barrett(), CylinderScene(0.035, 0.15), two);
  const GraspResult ra = a.Test(SideCandidate(0.035, 0.09)),
                    rb = b.Test(SideCandidate(0.035, 0.09));
  ASSERT_EQ(ra.outcome, Outcome::kEvaluated);
  EXPECT_EQ(rb.outcome, ra.outcome);
  EXPECT_EQ(rb.quality.epsilon, ra.quality.epsilon);
  EXPECT_EQ(rb.contacts.size(), ra.contacts.size());
  TesterOptions none;
  none.threads = 0;
  std::string error;
  EXPECT_FALSE(none.IsValid(&error));
  EXPECT_NE(error.find("threads"), std::string::npos) << error;
  EXPECT_THROW(GraspTester(Barrett(), CylinderScene(0.035, 0.15), none), std::invalid_argument);
}

TEST(GraspTesterTest, ApproachThatMissesTheObjectHasNoContact) {
  const GraspTester tester(Barrett(), CylinderScene(0.035, 0.15), TesterOptions{});
  GraspCandidate c = SideCandidate(0.035, 0.09);
  c.X_WH_start.translation().z() += 0.5;  // far above the cylinder
  EXPECT_EQ(tester.Test(c).outcome, Outcome::kNoContact);
}

// A side grasp from 12 cm in `s` with at most 3 back-offs ends blocked after using all of them.
void ExpectBlockedThroughThreeBackoffs(const GraspScene& s) {
  TesterOptions o;
  o.max_backoffs = 3;
  const GraspTester tester(Barrett(), s, o);
  const GraspResult r = tester.Test(SideCandidate(0.035, 0.12));
  EXPECT_EQ(r.outcome, Outcome::kBlocked);
  EXPECT_EQ(r.backoffs, 4);
}

TEST(GraspTesterTest, ObstacleBetweenFingersAndObjectBlocksTheGrasp) {
  // A wall in front of the palm, with the object behind it: the hand stops on the wall, the fingers
  // close on the wall side, backing off never lets them reach the object.
  GraspScene s = CylinderScene(0.035, 0.15);
  model::TriangleMesh wall = model::Tessellate(model::Box(0.01, 0.6, 0.6));
  for (auto& v : wall.vertices) v.x() += 0.06;
  s.obstacles_W.push_back(wall);
  ExpectBlockedThroughThreeBackoffs(s);
}

TEST(GraspTesterTest, RigidMotionOfObjectAndGraspChangesResultsOnlyWithinTheContactTolerance) {
  constexpr double kRadius = 0.035, kHeight = 0.15;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.4, 0.1, -0.3);
  GraspScene moved = CylinderScene(kRadius, kHeight);
  moved.object_W = moved.object_W.Transformed(X);
  moved.center_W = X * moved.center_W;
  const GraspTester a(Barrett(), CylinderScene(kRadius, kHeight), TesterOptions{});
  const GraspTester b(Barrett(), moved, TesterOptions{});
  GraspCandidate c = SideCandidate(kRadius, 0.09);
  const GraspResult ra = a.Test(c);
  c.X_WH_start = X * c.X_WH_start;
  const GraspResult rb = b.Test(c);
  ASSERT_EQ(ra.outcome, Outcome::kEvaluated);
  ASSERT_EQ(rb.outcome, Outcome::kEvaluated);
  // Bisection stops within the contact tolerance (0.5 mm), not at one exact place, and rounding in
  // the two frames can decide the last bisection step differently: the closed grasps agree to
  // that tolerance. Which link vertices lie within the 1 mm touch distance can differ with it, so
  // epsilon agrees only to ~25% (the quality measure itself is invariant to 1e-9: quality_test).
  EXPECT_TRUE(testing_util::IsometryNear(X * ra.X_WH, rb.X_WH, 1e-3, 1e-9));
  EXPECT_EQ(ra.quality.force_closure, rb.quality.force_closure);
  EXPECT_NEAR(ra.quality.epsilon, rb.quality.epsilon, 0.25 * ra.quality.epsilon);
}

TEST(PlannerTest, ResultsDoNotDependOnTheNumberOfThreads) {
  const model::Primitive body{"body", model::Cylinder(0.035, 0.15), Eigen::Isometry3d::Identity(),
                              std::nullopt, std::nullopt};
  PlannerOptions one, four;
  four.threads = 4;
  const ObjectPlan a = PlanObject("can", {body}, Barrett(), CylinderScene(0.035, 0.15), one);
  const ObjectPlan b = PlanObject("can", {body}, Barrett(), CylinderScene(0.035, 0.15), four);
  ASSERT_EQ(a.ranked.size(), b.ranked.size());
  EXPECT_GT(a.stats.force_closure, 0);
  for (size_t i = 0; i < a.ranked.size(); ++i) {
    EXPECT_EQ(a.ranked[i].quality.epsilon, b.ranked[i].quality.epsilon);
    EXPECT_EQ(a.ranked[i].X_WH.matrix(), b.ranked[i].X_WH.matrix());
  }
  // Best first.
  for (size_t i = 1; i < a.ranked.size(); ++i) {
    EXPECT_GE(a.ranked[i - 1].quality.epsilon, a.ranked[i].quality.epsilon);
  }
}

TEST(PlannerTest, RobustRankingPutsGraspsThatFailTheCheckBelowThoseThatHoldOnBoth) {
  const model::Primitive body{"body", model::Cylinder(0.035, 0.15), Eigen::Isometry3d::Identity(),
                              std::nullopt, std::nullopt};
  PlannerOptions options;
  const ObjectPlan plan = PlanObject("can", {body}, Barrett(), CylinderScene(0.035, 0.15), options);
  // The other model: the same can, with a wall where the starts on the +x side stand, so those
  // grasps fail the check.
  GraspScene other = CylinderScene(0.035, 0.15);
  model::TriangleMesh wall = model::Tessellate(model::Box(0.05, 0.6, 0.6));
  for (auto& v : wall.vertices) v.x() += 0.115;
  other.obstacles_W.push_back(wall);
  ObjectPlan robust = plan, robust4 = plan;
  CrossCheckAndRank(Barrett(), other, "walled", options, &robust);
  PlannerOptions four = options;
  four.threads = 4;
  CrossCheckAndRank(Barrett(), other, "walled", four, &robust4);

  ASSERT_EQ(robust.checks.size(), plan.ranked.size());
  EXPECT_EQ(robust.checked_on, "walled");
  int failed = 0, held = 0;
  bool reordered = false;  // a grasp failing the check ranked above one holding on both before
  double best_failed_epsilon = 0;
  for (const auto& g : plan.ranked) {
    if (!g.quality.force_closure) continue;
    const bool holds =
        GraspTester(Barrett(), other, options.tester).Test(g.candidate).quality.force_closure;
    if (!holds) best_failed_epsilon = std::max(best_failed_epsilon, g.quality.epsilon);
    if (holds && g.quality.epsilon < best_failed_epsilon) reordered = true;
  }
  ASSERT_TRUE(reordered) << "the wall must make a better grasp of the plan fail the check";
  bool seen_failure = false;
  for (size_t i = 0; i < robust.ranked.size(); ++i) {
    const GraspResult& g = robust.ranked[i];
    const CrossCheck& c = robust.checks[i];
    // Some grasp holds on both: only the force-closure grasps are re-executed.
    EXPECT_EQ(c.tested, g.quality.force_closure);
    EXPECT_EQ(c.robust_epsilon, std::min(g.quality.epsilon, c.quality.epsilon));
    if (i > 0) {
      const CrossCheck& p = robust.checks[i - 1];
      // Holding on the check first; then fewer critical contacts; then the worse epsilon.
      EXPECT_GE(p.quality.force_closure, c.quality.force_closure);
      if (p.quality.force_closure == c.quality.force_closure) {
        EXPECT_LE(p.critical_contacts, c.critical_contacts);
        if (p.critical_contacts == c.critical_contacts) {
          EXPECT_GE(p.robust_epsilon, c.robust_epsilon);
        }
      }
    }
    const bool both = g.quality.force_closure && c.quality.force_closure;
    if (both) {
      ++held;
      EXPECT_FALSE(seen_failure) << "rank " << i + 1 << " holds on both after a failure";
    } else {
      seen_failure = true;
      failed += g.quality.force_closure;
    }
    EXPECT_EQ(g.X_WH.matrix(), robust4.ranked[i].X_WH.matrix());
    EXPECT_EQ(c.robust_epsilon, robust4.checks[i].robust_epsilon);
  }
  EXPECT_GT(held, 0);
  EXPECT_GT(failed, 0);
}

TEST(PlannerTest, SupportRulesGraspALyingCanTheTableLetsFewPaperGraspsHold) {
  // A can of radius 35 mm lying along y on a table whose top is the plane z = -0.035.
  const Eigen::Isometry3d X_WP(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  const model::Primitive body{"body", model::Cylinder(0.035, 0.15), X_WP, std::nullopt,
                              std::nullopt};
  GraspScene scene = CylinderScene(0.035, 0.15);
  for (auto& v : scene.object_W.vertices) v = X_WP * v;
  model::TriangleMesh table = model::Tessellate(model::Box(0.8, 0.8, 0.02));
  for (auto& v : table.vertices) v.z() -= 0.045;
  scene.obstacles_W.push_back(table);
  PlannerOptions paper, with_support;
  SupportPlane top;
  top.p_W = Eigen::Vector3d(0, 0, -0.035);
  with_support.generation.support = top;
  const ObjectPlan a = PlanObject("can", {body}, Barrett(), scene, paper);
  const ObjectPlan b = PlanObject("can", {body}, Barrett(), scene, with_support);
  int support_closures = 0;
  for (const auto& g : b.ranked) {
    support_closures += g.quality.force_closure && g.candidate.rule.rfind("support_", 0) == 0;
  }
  EXPECT_GT(support_closures, 0);
  EXPECT_GT(b.stats.force_closure, a.stats.force_closure);
  for (const auto& c : b.candidates) {
    EXPECT_TRUE(Barrett().preshapes().count(c.preshape)) << c.preshape;
    EXPECT_LE(c.X_WH_start.linear().col(2).z(), std::sin(10 * M_PI / 180)) << c.rule;
  }
}

// A table whose top is the plane z = 0 (a box 2 cm thick), and its plane.
std::pair<model::TriangleMesh, SupportPlane> TableAtZero() {
  model::TriangleMesh table = model::Tessellate(model::Box(0.8, 0.8, 0.02));
  for (auto& v : table.vertices) v.z() -= 0.01;
  return {table, SupportPlane{}};
}

TEST(PlannerTest, AGlassFlaskOnATableIsHeldByItsNeck) {
  // The generator's flask (a cone body, a cylinder neck) at the size of sim seed 12, glass: the
  // body's half-angle (12.3 deg) is steeper than the friction cone of glass on plastic links
  // (mu 0.2, 11.3 deg), so only the neck can hold it.
  const double sh = 0.17588549928582445 / 0.175, sr = 0.03824428614171656 / 0.051;
  model::SceneObject flask;
  flask.name = "flask";
  flask.material = "glass";
  flask.primitives = {
      {"body", model::Cone(0.051 * sr, 0.175 * sh), model::MakePose(Eigen::Vector3d(0, 0, 0.0875 * sh), {0, 0, 0, 1}), std::nullopt, std::nullopt},
      {"neck", model::Cylinder(0.018 * sr, 0.055 * sh), model::MakePose(Eigen::Vector3d(0, 0, 0.1525 * sh), {0, 0, 0, 1}), std::nullopt, std::nullopt}};
  GraspScene scene;
  scene.object_W = model::PrimitivesMesh(flask);
  scene.object_material = "glass";
  scene.center_W = model::CenterOfMass(flask);
  scene.torque_scale = 0.15;
  auto [table, top] = TableAtZero();
  scene.obstacles_W.push_back(table);
  PlannerOptions options;
  options.tester.compute_volume = false;
  options.generation.support = top;
  const ObjectPlan plan = PlanObject("flask", flask.primitives, Barrett(), scene, options);
  ASSERT_GT(plan.stats.force_closure, 0);
  const double neck_bottom = (0.1525 - 0.0275) * sh;
  for (const auto& g : plan.ranked) {
    if (!g.quality.force_closure) continue;
    int on_neck = 0;
    for (const auto& c : g.contacts) on_neck += c.contact.p_W.z() > neck_bottom - 1e-3;
    EXPECT_GE(on_neck, 2) << g.candidate.rule << " on " << g.candidate.primitive;
  }
}

TEST(PlannerTest, ALyingConeOnATableGetsAnEndGraspThatHoldsAtPlasticFriction) {
  // Sim seed 19's lying cone (r 44.5 mm, h 175 mm, plastic): apex and base rim on the table, the
  // axis rising from the apex at the half-angle. The palm on its base face pushes it along the axis.
  const double r = 0.04452956003249732, h = 0.17526879544555962, alpha = std::atan(r / h);
  // z_P (toward the apex) descends by alpha; the lowest generatrix lies on z = 0.
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = model::RotationFromZX(Eigen::Vector3d(std::cos(alpha), 0, -std::sin(alpha)),
                                        Eigen::Vector3d(std::sin(alpha), 0, std::cos(alpha)));
  // The apex at the origin (on the table); the centre h/2 back along the axis.
  X_WP.translation() = -h / 2 * X_WP.linear().col(2);
  const model::Primitive body{"body", model::Cone(r, h), X_WP, std::nullopt, std::nullopt};
  GraspScene scene;
  scene.object_W = model::Tessellate(model::Cone(r, h), 64);
  for (auto& v : scene.object_W.vertices) v = X_WP * v;
  scene.object_material = "plastic";
  scene.center_W = X_WP * Eigen::Vector3d(0, 0, -h / 4);
  scene.torque_scale = std::hypot(r, 0.75 * h);
  double low = 1e9;
  for (const auto& v : scene.object_W.vertices) low = std::min(low, v.z());
  ASSERT_NEAR(low, 0, 1e-6);
  auto [table, top] = TableAtZero();
  scene.obstacles_W.push_back(table);
  PlannerOptions options;
  options.tester.compute_volume = false;
  options.generation.support = top;
  const ObjectPlan plan = PlanObject("cone", {body}, Barrett(), scene, options);
  int ends = 0, end_closures = 0;
  for (const auto& g : plan.ranked) {
    if (g.candidate.rule != "support_end") continue;
    ++ends;
    end_closures += g.quality.force_closure;
    // Every closed hand stays above the table (the start clears it by 1 cm).
    EXPECT_GT(g.X_WH.translation().z(), 0) << g.candidate.preshape;
  }
  EXPECT_GT(ends, 0);
  EXPECT_GT(end_closures, 0);
  for (const auto& g : plan.ranked) {
    if (!g.quality.force_closure) continue;
    for (const auto& c : g.contacts) EXPECT_NEAR(c.contact.friction, 0.3, 1e-12);
  }
}

TEST(PlannerTest, HoldingFrictionIsTheSmallestFrictionWithForceClosure) {
  // Three contacts at +x, +y, +z of the unit sphere, normals to the centre: force closure exactly
  // for mu > 1/sqrt(2) (docs/quality.md).
  std::vector<Contact> three;
  for (int k = 0; k < 3; ++k) three.push_back(Contact{Eigen::Vector3d::Unit(k), -Eigen::Vector3d::Unit(k), 0});
  const double mu = HoldingFriction(three, 1.0, 1e-4);
  EXPECT_NEAR(mu, 1 / std::sqrt(2.0), 2e-4);
  EXPECT_GE(mu, 1 / std::sqrt(2.0));
  EXPECT_TRUE(std::isinf(HoldingFriction(three, 0.6)));
  // Two antipodal point contacts never resist the torque about their line.
  EXPECT_TRUE(std::isinf(HoldingFriction({three[0], Contact{-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), 0}}, 2.0)));
  EXPECT_THROW(HoldingFriction(three, -1), std::invalid_argument);
}

TEST(PlannerTest, CriticalContactsAreTheContactsAClosureCannotLose) {
  // Three contacts at +x, +y, +z of the unit sphere, normals to the centre, mu 1: force closure
  // (docs/quality.md), and with two of them none: every one is critical.
  std::vector<Contact> three;
  for (int k = 0; k < 3; ++k) {
    three.push_back(Contact{Eigen::Vector3d::Unit(k), -Eigen::Vector3d::Unit(k), 1.0});
  }
  EXPECT_EQ(CriticalContacts(three), 3);
  // The same at mu 0.5 has no force closure at all: nothing to lose.
  std::vector<Contact> slippery = three;
  for (auto& c : slippery) c.friction = 0.5;
  EXPECT_EQ(CriticalContacts(slippery), 0);
  // Add the contact opposite +x: without any one of the four, the other three still hold (those
  // without +y or +z are two opposite contacts and a third; those without +x or -x the three of
  // before, or their mirror image), so none is critical.
  std::vector<Contact> four = three;
  four.push_back(Contact{-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), 1.0});
  EXPECT_EQ(CriticalContacts(four), 0);
  // Fewer than two contacts never hold.
  EXPECT_EQ(CriticalContacts({three[0]}), 0);
  EXPECT_EQ(CriticalContacts({}), 0);
}

// The plan of a plastic can (radius 35 mm, 15 cm tall) standing in free space.
ObjectPlan PlanCan(const PlannerOptions& options) {
  const model::Primitive body{"body", model::Cylinder(0.035, 0.15), Eigen::Isometry3d::Identity(),
                              std::nullopt, std::nullopt};
  return PlanObject("can", {body}, Barrett(), CylinderScene(0.035, 0.15), options);
}

// The friction search and the critical-contact counts ask HasForceClosure(); on the contacts a plan
// finds (each grasp's, at frictions from none to rubber's, with every contact left out in turn, in
// the default frame and the object's) it answers as EvaluateQuality() does.
TEST(PlannerTest, HasForceClosureAgreesWithEvaluateQualityOnPlannedContacts) {
  const ObjectPlan plan = PlanCan(PlannerOptions{});
  const GraspScene scene = CylinderScene(0.035, 0.15);
  QualityOptions object_frame;
  object_frame.compute_volume = false;
  object_frame.center = scene.center_W;
  object_frame.torque_scale = scene.torque_scale;
  int holds = 0, fails = 0;
  for (size_t i = 0; i < plan.ranked.size(); ++i) {
    std::vector<Contact> all;
    for (const auto& c : plan.ranked[i].contacts) all.push_back(c.contact);
    for (double mu : {0.0, 0.1, 0.2, 0.3, 0.5, 1.0}) {
      for (auto& c : all) c.friction = mu;
      for (size_t left_out = 0; left_out <= all.size(); ++left_out) {
        std::vector<Contact> cs = all;
        if (left_out < all.size()) cs.erase(cs.begin() + static_cast<long>(left_out));
        for (const QualityOptions& o : {QualityOptions{}, object_frame}) {
          const QualityResult full = EvaluateQuality(cs, o);
          EXPECT_EQ(HasForceClosure(cs, o), full.force_closure)
              << "grasp " << i << ", mu " << mu << ", without contact " << left_out << "\n"
              << full.ToString();
          ++(full.force_closure ? holds : fails);
        }
      }
    }
  }
  EXPECT_GT(holds, 50);
  EXPECT_GT(fails, 50);
}

TEST(PlannerTest, AmongGraspsHoldingOnTheCheckThoseHoldingInTheBareSceneComeFirst) {
  PlannerOptions options;
  options.tester.compute_volume = false;
  const ObjectPlan plan = PlanCan(options);
  // The bare scene: the same can with a wall where the starts on the +x side stand, so that some
  // grasps holding on the check (the plain can) fail there.
  GraspScene bare = CylinderScene(0.035, 0.15);
  model::TriangleMesh wall = model::Tessellate(model::Box(0.05, 0.6, 0.6));
  for (auto& v : wall.vertices) v.x() += 0.115;
  bare.obstacles_W.push_back(wall);
  ObjectPlan robust = plan;
  CrossCheckAndRank(Barrett(), CylinderScene(0.035, 0.15), "plastic", options, &robust, bare);
  const GraspTester bare_tester(Barrett(), bare, options.tester);
  int bare_held = 0, bare_failed = 0;
  bool seen_bare_failure = false;
  for (size_t i = 0; i < robust.ranked.size(); ++i) {
    const CrossCheck& c = robust.checks[i];
    if (!c.quality.force_closure) {
      EXPECT_FALSE(c.bare_force_closure);
      continue;
    }
    const GraspResult b = bare_tester.Test(robust.ranked[i].candidate);
    const bool holds = b.outcome == Outcome::kEvaluated && b.quality.force_closure;
    EXPECT_EQ(c.bare_force_closure, holds) << "rank " << i + 1;
    (holds ? bare_held : bare_failed)++;
    if (!holds) seen_bare_failure = true;
    EXPECT_FALSE(holds && seen_bare_failure) << "rank " << i + 1 << " holds bare after a failure";
  }
  EXPECT_GT(bare_held, 0);
  EXPECT_GT(bare_failed, 0);
  // Without a bare scene the check's own closure stands for it.
  ObjectPlan plain = plan;
  CrossCheckAndRank(Barrett(), CylinderScene(0.035, 0.15), "plastic", options, &plain);
  for (const CrossCheck& c : plain.checks) {
    EXPECT_EQ(c.bare_force_closure, c.quality.force_closure);
  }
}

TEST(PlannerTest, TheLeadingGraspsAreRankedByHowManyShiftedStartsHoldOnTheCheck) {
  PlannerOptions options;
  options.tester.compute_volume = false;
  const ObjectPlan plan = PlanCan(options);
  ObjectPlan robust = plan;
  CrossCheckAndRank(Barrett(), CylinderScene(0.035, 0.15), "plastic", options, &robust);
  const GraspTester tester(Barrett(), CylinderScene(0.035, 0.15), options.tester);
  int leaders = 0;
  while (leaders < std::min<int>(kShiftedLeaders, robust.ranked.size()) &&
         robust.checks[leaders].quality.force_closure) {
    ++leaders;
  }
  ASSERT_GT(leaders, 1);
  for (int i = 0; i < static_cast<int>(robust.ranked.size()); ++i) {
    const CrossCheck& c = robust.checks[i];
    if (i >= leaders) {
      EXPECT_EQ(c.shifted_holds, 0) << "rank " << i + 1;
      continue;
    }
    if (i > 0) {
      EXPECT_GE(robust.checks[i - 1].shifted_holds, c.shifted_holds) << "rank " << i + 1;
    }
    // The count is that of the four starts 1 mm off along the palm's x and y axes.
    int held = 0;
    for (int axis = 0; axis < 2; ++axis) {
      for (int sign : {1, -1}) {
        GraspCandidate shifted = robust.ranked[i].candidate;
        shifted.X_WH_start.translation() +=
            sign * kShiftedStart * shifted.X_WH_start.linear().col(axis);
        const GraspResult r = tester.Test(shifted);
        held += r.outcome == Outcome::kEvaluated && r.quality.force_closure;
      }
    }
    EXPECT_EQ(c.shifted_holds, held) << "rank " << i + 1;
  }
}

// The can of the bare-scene test above with its wall: some grasps that hold on the check fail in
// the bare scene.
GraspScene WalledCan() {
  GraspScene bare = CylinderScene(0.035, 0.15);
  model::TriangleMesh wall = model::Tessellate(model::Box(0.05, 0.6, 0.6));
  for (auto& v : wall.vertices) v.x() += 0.115;
  bare.obstacles_W.push_back(wall);
  return bare;
}

// Whether `a` ranks before `b` by the keys of `keys` (CrossCheckAndRank's order without the plan's
// own order, the last tie-break).
bool KeysRankBefore(const RankingKeys& keys, const CrossCheck& a, const CrossCheck& b) {
  if (keys.check && a.quality.force_closure != b.quality.force_closure) {
    return a.quality.force_closure;
  }
  if (keys.bare && a.bare_force_closure != b.bare_force_closure) return a.bare_force_closure;
  if (keys.clear && a.RanksAsClear() != b.RanksAsClear()) return a.RanksAsClear();
  if (keys.critical && a.critical_contacts != b.critical_contacts) {
    return a.critical_contacts < b.critical_contacts;
  }
  if (keys.epsilon && a.robust_epsilon != b.robust_epsilon) {
    return a.robust_epsilon > b.robust_epsilon;
  }
  if (keys.friction && a.check_friction != b.check_friction) {
    return a.check_friction < b.check_friction;
  }
  return keys.friction && a.holding_friction < b.holding_friction;
}

// The can with a post 1 cm square beside it, which some fingers meet and still hold the can.
GraspScene PostedCan() {
  GraspScene scene = CylinderScene(0.035, 0.15);
  model::TriangleMesh post = model::Tessellate(model::Box(0.01, 0.01, 0.3));
  for (auto& v : post.vertices) v += Eigen::Vector3d(0.05, 0.06, 0);
  scene.obstacles_W.push_back(post);
  return scene;
}

// Checked on the can with its post, with the plain can as the bare scene (the post left out), a
// grasp is clear when its check never met the post: its bare run is then the very same run.
TEST(PlannerTest, GraspsWhoseCheckMeetsOnlyTheObjectAndTheBareSceneComeFirst) {
  PlannerOptions options;
  options.tester.compute_volume = false;
  const ObjectPlan plan = PlanCan(options);
  ObjectPlan robust = plan;
  CrossCheckAndRank(Barrett(), PostedCan(), "plastic", options, &robust,
                    CylinderScene(0.035, 0.15));
  const GraspTester check(Barrett(), PostedCan(), options.tester);
  const GraspTester bare(Barrett(), CylinderScene(0.035, 0.15), options.tester);
  int clear = 0, met_post = 0, changed_by_post = 0;
  for (size_t i = 0; i < robust.ranked.size(); ++i) {
    const CrossCheck& c = robust.checks[i];
    if (!c.tested || c.outcome != Outcome::kEvaluated) continue;
    const GraspResult r = check.Test(robust.ranked[i].candidate);
    const GraspResult b = bare.Test(robust.ranked[i].candidate);
    const bool same = b.outcome == r.outcome && b.dofs == r.dofs &&
                      b.X_WH.matrix() == r.X_WH.matrix() && b.contacts.size() == r.contacts.size();
    if (c.clear) {
      ++clear;
      EXPECT_TRUE(same) << "rank " << i + 1 << " is clear but the post changes its run";
    } else {
      ++met_post;
      changed_by_post += !same;
    }
    // Among the grasps that hold on the check, bare alike, the clear ones come first.
    if (i > 0 && robust.checks[i - 1].quality.force_closure && c.quality.force_closure &&
        robust.checks[i - 1].bare_force_closure == c.bare_force_closure && c.clear) {
      EXPECT_TRUE(robust.checks[i - 1].clear)
          << "rank " << i + 1 << " is clear after one that is not";
    }
  }
  EXPECT_GT(clear, 0);
  EXPECT_GT(met_post, 0);
  EXPECT_GT(changed_by_post, 0);
  // Left out, the key no longer orders, and without a bare scene every grasp is clear.
  PlannerOptions without = options;
  without.ranking = RankingKeysWithout("clear");
  ObjectPlan unordered = plan;
  CrossCheckAndRank(Barrett(), PostedCan(), "plastic", without, &unordered,
                    CylinderScene(0.035, 0.15));
  ASSERT_EQ(unordered.ranked.size(), robust.ranked.size());
  int moved = 0;
  for (size_t i = 0; i < unordered.ranked.size(); ++i) {
    const auto& start = unordered.ranked[i].candidate.X_WH_start.matrix();
    size_t k = 0;
    while (k < robust.ranked.size() && robust.ranked[k].candidate.X_WH_start.matrix() != start) ++k;
    ASSERT_LT(k, robust.ranked.size()) << "rank " << i + 1 << " is not in the whole ranking";
    EXPECT_EQ(unordered.checks[i].clear, robust.checks[k].clear)
        << "rank " << i + 1 << ": the key's value does not depend on whether it orders";
    moved += k != i;
  }
  EXPECT_GT(moved, 0);
  ObjectPlan plain = plan;
  CrossCheckAndRank(Barrett(), PostedCan(), "plastic", options, &plain);
  for (const CrossCheck& c : plain.checks) {
    if (c.tested && c.outcome == Outcome::kEvaluated) {
      EXPECT_TRUE(c.clear);
    }
  }
}

TEST(PlannerTest, AKeyLeftOutOfTheRankingNoLongerOrders) {
  PlannerOptions options;
  options.tester.compute_volume = false;
  const ObjectPlan plan = PlanCan(options);
  for (const char* without : {"shifted", "bare,shifted", "epsilon,shifted", "check,bare,shifted"}) {
    PlannerOptions o = options;
    o.ranking = RankingKeysWithout(without);
    ObjectPlan r = plan;
    CrossCheckAndRank(Barrett(), CylinderScene(0.035, 0.15), "plastic", o, &r, WalledCan());
    ASSERT_EQ(r.ranked.size(), plan.ranked.size());
    for (size_t i = 0; i < r.checks.size(); ++i) {
      // Without "shifted" the leading grasps are not run from their shifted starts.
      EXPECT_EQ(r.checks[i].shifted_holds, 0) << without << ", rank " << i + 1;
      if (i > 0) {
        EXPECT_FALSE(KeysRankBefore(o.ranking, r.checks[i], r.checks[i - 1]))
            << without << ": rank " << i + 1 << " goes before rank " << i;
      }
    }
    // The keys left out do not order: each of these left out in turn leaves some pair in the order
    // that key alone would swap.
    const RankingKeys all;
    int against = 0;
    for (size_t i = 1; i < r.checks.size(); ++i) {
      against += KeysRankBefore(all, r.checks[i], r.checks[i - 1]);
    }
    if (std::string(without) == "shifted") {
      EXPECT_EQ(against, 0);
    } else {
      EXPECT_GT(against, 0) << without;
    }
  }
}

TEST(PlannerTest, RankingKeysAreLeftOutByName) {
  const RankingKeys none = RankingKeysWithout("");
  EXPECT_TRUE(none.check && none.bare && none.critical && none.epsilon && none.friction &&
              none.shifted);
  const RankingKeys two = RankingKeysWithout("critical,shifted");
  EXPECT_TRUE(two.check && two.bare && two.epsilon && two.friction);
  EXPECT_FALSE(two.critical || two.shifted);
  EXPECT_THROW_MESSAGE(RankingKeysWithout("critical,volume"),
                       "unknown key \"volume\" \\(the keys: check, weight, bare");
  EXPECT_THROW_MESSAGE(RankingKeysWithout("bare,bare"), "\"bare\" given twice");
  EXPECT_THROW_MESSAGE(RankingKeysWithout("bare,"), "a trailing comma");
  EXPECT_THROW_MESSAGE(RankingKeysWithout(",bare"), "unknown key \"\"");
}

TEST(PlannerTest, WhenNoGraspHoldsOnBothModelsThoseHoldingOnTheCheckComeFirst) {
  // Planned on a frictionless can, no grasp has force closure; the check, on the same can of
  // plastic, is run for every grasp, and those that hold there come first.
  const model::Primitive body{"body", model::Cylinder(0.035, 0.15), Eigen::Isometry3d::Identity(),
                              std::nullopt, std::nullopt};
  PlannerOptions options;
  options.tester.compute_volume = false;
  GraspScene slippery = CylinderScene(0.035, 0.15);
  slippery.object_material = "frictionless";
  const ObjectPlan plan = PlanObject("can", {body}, Barrett(), slippery, options);
  ASSERT_EQ(plan.stats.force_closure, 0);
  ASSERT_GT(plan.ranked.size(), 3u);
  ObjectPlan robust = plan;
  CrossCheckAndRank(Barrett(), CylinderScene(0.035, 0.15), "plastic", options, &robust);
  int held = 0;
  bool seen_failure = false;
  for (size_t i = 0; i < robust.ranked.size(); ++i) {
    const CrossCheck& c = robust.checks[i];
    EXPECT_TRUE(c.tested) << "rank " << i + 1;
    if (c.quality.force_closure) {
      ++held;
      EXPECT_FALSE(seen_failure) << "rank " << i + 1 << " holds on the check after a failure";
      EXPECT_LE(c.check_friction, 0.3 + 1e-12);
    } else {
      seen_failure = true;
    }
  }
  EXPECT_GT(held, 0);
  EXPECT_LT(held, static_cast<int>(robust.ranked.size()));
}

TEST(PlannerTest, WhenTheCheckRejectsEveryGraspTheLeastFrictionNeededComesFirst) {
  const model::Primitive body{"body", model::Cylinder(0.035, 0.15), Eigen::Isometry3d::Identity(),
                              std::nullopt, std::nullopt};
  PlannerOptions options;
  options.tester.compute_volume = false;
  const ObjectPlan plan = PlanObject("can", {body}, Barrett(), CylinderScene(0.035, 0.15), options);
  ASSERT_GT(plan.stats.force_closure, 1);
  // The same can without friction: every check fails, so the robust epsilons tie at 0.
  GraspScene slippery = CylinderScene(0.035, 0.15);
  slippery.object_material = "frictionless";
  ObjectPlan robust = plan;
  CrossCheckAndRank(Barrett(), slippery, "frictionless", options, &robust);
  // No grasp holds on both, so every grasp is re-executed; the friction the check's contacts need
  // decides, then the friction the plan's need.
  std::pair<double, double> previous{0, 0};
  int finite = 0;
  for (size_t i = 0; i < robust.ranked.size(); ++i) {
    const CrossCheck& c = robust.checks[i];
    EXPECT_TRUE(c.tested);
    EXPECT_EQ(c.robust_epsilon, 0);
    EXPECT_FALSE(c.quality.force_closure);
    EXPECT_EQ(c.critical_contacts, 0);
    const std::pair<double, double> key{c.check_friction, c.holding_friction};
    EXPECT_GE(key, previous) << "rank " << i + 1;
    previous = key;
    // The plan's contacts all had plastic's 0.3: its force-closure grasps hold at 0.3 or less, the
    // others need more (up to rubber's 1.0) or cannot hold.
    if (robust.ranked[i].quality.force_closure) {
      ++finite;
      EXPECT_LE(c.holding_friction, 0.3 + 1e-12);
    } else {
      EXPECT_GT(c.holding_friction, 0.3 - 0.005);
      EXPECT_TRUE(std::isinf(c.holding_friction) || c.holding_friction <= 1.0);
    }
  }
  EXPECT_EQ(finite, plan.stats.force_closure);
}

// Occupied voxels on the grid of `resolution` filling the axis-aligned box [lo, hi].
model::OccupiedVoxels VoxelBlock(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                 double resolution) {
  model::OccupiedVoxels v;
  v.resolution = resolution;
  const Eigen::Array3i n = ((hi - lo) / resolution).array().ceil().cast<int>();
  for (int i = 0; i < n.x(); ++i) {
    for (int j = 0; j < n.y(); ++j) {
      for (int k = 0; k < n.z(); ++k) {
        v.centers_W.push_back(lo + resolution * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
      }
    }
  }
  return v;
}

TEST(GraspTesterTest, ObstacleVoxelsBlockLikeAnObstacleMesh) {
  // The wall of ObstacleBetweenFingersAndObjectBlocksTheGrasp, as 5 mm occupancy cells.
  GraspScene s = CylinderScene(0.035, 0.15);
  s.obstacle_voxels_W = VoxelBlock({0.055, -0.3, -0.3}, {0.065, 0.3, 0.3}, 0.005);
  ExpectBlockedThroughThreeBackoffs(s);
}

TEST(GraspTesterTest, PrebuiltObstacleVoxelsBlockTheSameAndMustMatch) {
  // The same wall, built once and handed to the tester: blocked the same way.
  GraspScene s = CylinderScene(0.035, 0.15);
  s.obstacle_voxels_W = VoxelBlock({0.055, -0.3, -0.3}, {0.065, 0.3, 0.3}, 0.005);
  s.obstacle_voxels_built = BuildVoxelObstacles(s.obstacle_voxels_W);
  ExpectBlockedThroughThreeBackoffs(s);
  // Voxels that are not the ones it was built from are refused.
  GraspScene other = s;
  other.obstacle_voxels_W.centers_W.pop_back();
  EXPECT_THROW_MESSAGE(GraspTester(Barrett(), other, TesterOptions{}),
                       "obstacle_voxels_built was not built from obstacle_voxels_W");
  // No voxels, built: nothing in the way.
  GraspScene empty = CylinderScene(0.035, 0.15);
  empty.obstacle_voxels_built = BuildVoxelObstacles(empty.obstacle_voxels_W);
  EXPECT_EQ(GraspTester(Barrett(), empty, TesterOptions{}).Test(SideCandidate(0.035, 0.09)).outcome,
            Outcome::kEvaluated);
}

TEST(GraspTesterTest, PrebuiltCollisionMeshesGiveTheSameResultsAndMustMatch) {
  // The wall of ObstacleBetweenFingersAndObjectBlocksTheGrasp and the object, built once and
  // handed to the tester: blocked the same way, and a free grasp closes exactly as before.
  GraspScene s = CylinderScene(0.035, 0.15);
  model::TriangleMesh wall = model::Tessellate(model::Box(0.01, 0.6, 0.6));
  for (auto& v : wall.vertices) v.x() += 0.06;
  s.obstacles_W.push_back(wall);
  s.obstacles_W.push_back(model::TriangleMesh{});  // no triangles: nothing to build
  s.object_built = BuildCollisionMesh(s.object_W);
  s.obstacles_built = {BuildCollisionMesh(s.obstacles_W[0]), BuildCollisionMesh(s.obstacles_W[1])};
  ASSERT_NE(s.object_built, nullptr);
  EXPECT_EQ(s.obstacles_built[1], nullptr);
  ExpectBlockedThroughThreeBackoffs(s);

  GraspScene free = CylinderScene(0.035, 0.15);
  const GraspResult built_here =
      GraspTester(Barrett(), free, TesterOptions{}).Test(SideCandidate(0.035, 0.09));
  free.object_built = BuildCollisionMesh(free.object_W);
  const GraspResult shared =
      GraspTester(Barrett(), free, TesterOptions{}).Test(SideCandidate(0.035, 0.09));
  ASSERT_EQ(shared.outcome, Outcome::kEvaluated);
  EXPECT_EQ(shared.quality.epsilon, built_here.quality.epsilon);
  EXPECT_EQ(shared.closed.q, built_here.closed.q);

  // The tester collides with what it is handed, not with a tree of its own: the same wall built
  // a metre away (same counts) does not block.
  model::TriangleMesh far_wall = wall;
  for (auto& v : far_wall.vertices) v.x() += 1.0;
  GraspScene handed = s;
  handed.obstacles_built[0] = BuildCollisionMesh(far_wall);
  EXPECT_EQ(
      GraspTester(Barrett(), handed, TesterOptions{}).Test(SideCandidate(0.035, 0.12)).outcome,
      Outcome::kEvaluated);

  // Built meshes that are not the scene's are refused.
  GraspScene wrong_count = s;
  wrong_count.obstacles_built.pop_back();
  EXPECT_THROW_MESSAGE(GraspTester(Barrett(), wrong_count, TesterOptions{}),
                       "obstacles_built has 1 entries for 2 obstacles_W");
  GraspScene swapped = s;
  std::swap(swapped.obstacles_built[0], swapped.obstacles_built[1]);
  EXPECT_THROW_MESSAGE(GraspTester(Barrett(), swapped, TesterOptions{}),
                       "obstacles_built\\[0\\] was not built from its mesh");
  GraspScene other_object = s;
  other_object.object_built = BuildCollisionMesh(wall);
  EXPECT_THROW_MESSAGE(GraspTester(Barrett(), other_object, TesterOptions{}),
                       "object_built was not built from its mesh");
  // A mesh whose triangle names no vertex is refused when built.
  model::TriangleMesh bad = wall;
  bad.triangles[0][1] = static_cast<int>(bad.vertices.size());
  EXPECT_THROW(BuildCollisionMesh(bad), std::invalid_argument);
}

TEST(GraspTesterTest, VoxelPrefilterNeverMissesAnOverlapAndRejectsFarBoxes) {
  // An L of 5 mm voxels; random boxes: MayOverlap is true whenever a voxel's cube overlaps the
  // box (brute force), and false for most boxes more than a cell away from every voxel.
  model::OccupiedVoxels v = VoxelBlock({0.0, 0.0, 0.0}, {0.1, 0.02, 0.02}, 0.005);
  const model::OccupiedVoxels leg = VoxelBlock({0.0, 0.02, 0.0}, {0.02, 0.1, 0.02}, 0.005);
  v.centers_W.insert(v.centers_W.end(), leg.centers_W.begin(), leg.centers_W.end());
  const auto built = BuildVoxelObstacles(v);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> where(-0.04, 0.12), height(-0.05, 0.05), size(0.0, 0.03);
  int overlaps = 0, far = 0, rejected = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d lo(where(rng), where(rng), height(rng));
    const Eigen::AlignedBox3d box(lo, lo + Eigen::Vector3d(size(rng), size(rng), size(rng)));
    bool overlap = false;
    double gap = std::numeric_limits<double>::infinity();  // box to the nearest cube
    for (const auto& c : v.centers_W) {
      const Eigen::AlignedBox3d cube(c - Eigen::Vector3d::Constant(0.0025),
                                     c + Eigen::Vector3d::Constant(0.0025));
      overlap = overlap || box.intersects(cube);
      const Eigen::Vector3d apart = (box.min() - cube.max())
                                        .cwiseMax(cube.min() - box.max())
                                        .cwiseMax(Eigen::Vector3d::Zero());
      gap = std::min(gap, apart.norm());
    }
    const bool may = MayOverlap(*built, box);
    if (overlap) {
      ++overlaps;
      EXPECT_TRUE(may) << box.min().transpose() << " / " << box.max().transpose();
    } else if (gap > 0.005) {
      ++far;
      rejected += !may;
    }
  }
  EXPECT_GT(overlaps, 100);
  EXPECT_GT(far, 1000);
  EXPECT_EQ(rejected, far);
}

TEST(GraspTesterTest, FarObstacleVoxelsChangeNothing) {
  GraspScene s = CylinderScene(0.035, 0.15);
  const GraspTester plain(Barrett(), s, TesterOptions{});
  s.obstacle_voxels_W =
      VoxelBlock({-0.5, -0.5, -0.6}, {0.5, 0.5, -0.5}, 0.01);  // a floor far below
  const GraspTester with_voxels(Barrett(), s, TesterOptions{});
  const GraspResult a = plain.Test(SideCandidate(0.035, 0.09));
  const GraspResult b = with_voxels.Test(SideCandidate(0.035, 0.09));
  ASSERT_EQ(a.outcome, Outcome::kEvaluated);
  ASSERT_EQ(b.outcome, Outcome::kEvaluated);
  EXPECT_EQ(a.quality.epsilon, b.quality.epsilon);
  EXPECT_TRUE(testing_util::IsometryNear(a.X_WH, b.X_WH, 0.0, 0.0));
}

TEST(GraspTesterTest, VoxelsWithABadResolutionAreRejected) {
  GraspScene s = CylinderScene(0.035, 0.15);
  s.obstacle_voxels_W = VoxelBlock({0.1, 0, 0}, {0.11, 0.01, 0.01}, 0.005);
  s.obstacle_voxels_W.resolution = -1;
  EXPECT_THROW_MESSAGE(GraspTester(Barrett(), s, TesterOptions{}),
                       "resolution must be finite and > 0; got -1");
}

// An arm stand-in: reaches every palm pose whose origin has x below `max_x`, answering with
// [call count, x, y, z] and recording whether it was given the previous answer.
class FakeArm : public planning::ReachChecker {
 public:
  explicit FakeArm(double max_x) : max_x_(max_x) {}
  std::optional<Eigen::VectorXd> Reach(const Eigen::Isometry3d& X_WH,
                                       const Eigen::VectorXd* q_previous) const override {
    const int call = ++calls_;
    if (call > 1 && q_previous == nullptr) missing_previous_ = true;
    if (q_previous && (*q_previous)(0) != call - 1) missing_previous_ = true;
    if (X_WH.translation().x() >= max_x_) return std::nullopt;
    Eigen::VectorXd q(4);
    q << call, X_WH.translation();
    return q;
  }
  mutable std::atomic<int> calls_{0};
  mutable std::atomic<bool> missing_previous_{false};

 private:
  double max_x_;
};

TEST(GraspTesterTest, AnArmThatReachesEverythingChangesNothingButGivesJoints) {
  GraspScene s = CylinderScene(0.035, 0.15);
  const GraspResult plain =
      GraspTester(Barrett(), s, TesterOptions{}).Test(SideCandidate(0.035, 0.09));
  auto arm = std::make_shared<FakeArm>(1e9);
  s.arm = arm;
  const GraspResult r = GraspTester(Barrett(), s, TesterOptions{}).Test(SideCandidate(0.035, 0.09));
  ASSERT_EQ(r.outcome, Outcome::kEvaluated);
  EXPECT_EQ(r.quality.epsilon, plain.quality.epsilon);
  // Asked at the start, at every 5 mm step of the approach, and at the end, each time with the
  // previous answer; the joints returned are those of the final pose.
  EXPECT_GT(arm->calls_.load(), 5);
  EXPECT_FALSE(arm->missing_previous_.load());
  ASSERT_EQ(r.arm_joints.size(), 4);
  EXPECT_EQ(r.arm_joints(0), arm->calls_.load());
  EXPECT_TRUE(testing_util::CompareMatrices(r.arm_joints.tail<3>(), r.X_WH.translation(), 1e-15));
}

TEST(GraspTesterTest, PosesTheArmCannotReachAreDiscardedAsUnreachable) {
  GraspScene s = CylinderScene(0.035, 0.15);
  const GraspCandidate c = SideCandidate(0.035, 0.09);  // approaches along -x from x = 0.09
  // Not even the start.
  s.arm = std::make_shared<FakeArm>(0.0);
  EXPECT_EQ(GraspTester(Barrett(), s, TesterOptions{}).Test(c).outcome, Outcome::kUnreachable);
  // The start, but not the end of the approach (the palm stops near x = 0.035).
  s.arm = std::make_shared<FakeArm>(0.06);
  const GraspResult r = GraspTester(Barrett(), s, TesterOptions{}).Test(c);
  EXPECT_EQ(r.outcome, Outcome::kUnreachable);
  EXPECT_EQ(r.arm_joints.size(), 0);
  EXPECT_EQ(OutcomeName(Outcome::kUnreachable), "unreachable");
}


namespace {

// Bit for bit: the same steps gave the same grasp.
void ExpectSameResult(const GraspResult& a, const GraspResult& b, const std::string& what) {
  ASSERT_EQ(a.outcome, b.outcome) << what;
  EXPECT_TRUE(a.X_WH.matrix() == b.X_WH.matrix()) << what;
  EXPECT_TRUE(a.closed.q == b.closed.q) << what;
  EXPECT_TRUE(a.dofs == b.dofs) << what;
  EXPECT_EQ(a.backoffs, b.backoffs) << what;
  ASSERT_EQ(a.contacts.size(), b.contacts.size()) << what;
  for (size_t k = 0; k < a.contacts.size(); ++k) {
    EXPECT_EQ(a.contacts[k].link, b.contacts[k].link) << what;
    EXPECT_TRUE(a.contacts[k].contact.p_W == b.contacts[k].contact.p_W) << what << " contact " << k;
    EXPECT_TRUE(a.contacts[k].contact.nhat_W == b.contacts[k].contact.nhat_W) << what;
    EXPECT_EQ(a.contacts[k].contact.friction, b.contacts[k].contact.friction) << what;
  }
  EXPECT_EQ(a.quality.force_closure, b.quality.force_closure) << what;
  EXPECT_EQ(a.quality.epsilon, b.quality.epsilon) << what;
  EXPECT_EQ(a.quality.volume, b.quality.volume) << what;
}

// A can standing on a table, a box beside it and a block of occupancy cells behind it, all
// tilted and moved off the origin (as a sensor frame sees a table), with the can's primitive.
struct TableScene {
  GraspScene scene;
  model::Primitive body{"body", model::Cylinder(0.035, 0.15), Eigen::Isometry3d::Identity(),
                        std::nullopt, std::nullopt};
  Eigen::Isometry3d X_WS;  // the table's frame S: top face at z = 0
};

TableScene CanOnATiltedTable(int can_segments = 64) {
  TableScene t;
  t.X_WS = Eigen::Isometry3d::Identity();
  t.X_WS.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 0.3, 0).normalized()).matrix();
  t.X_WS.translation() = Eigen::Vector3d(0.1, -0.05, 0.6);
  auto at = [&](const model::Shape& shape, const Eigen::Vector3d& p_S, int segments) {
    Eigen::Isometry3d X_SP = Eigen::Isometry3d::Identity();
    X_SP.translation() = p_S;
    return model::Tessellate(shape, segments).Transformed(t.X_WS * X_SP);
  };
  t.body.X_WP = t.X_WS * Eigen::Translation3d(0, 0, 0.075);
  t.scene = CylinderScene(0.035, 0.15);
  t.scene.object_W = at(model::Cylinder(0.035, 0.15), {0, 0, 0.075}, can_segments);
  t.scene.center_W = t.X_WS * Eigen::Vector3d(0, 0, 0.075);
  t.scene.obstacles_W.push_back(at(model::Box(0.05, 0.05, 0.1), {0.085, 0.03, 0.05}, 16));
  t.scene.obstacles_W.push_back(at(model::Box(0.8, 0.6, 0.02), {0, 0, -0.01}, 16));
  const model::OccupiedVoxels block =
      VoxelBlock({-0.03, -0.11, 0.0}, {0.03, -0.09, 0.12}, 0.005);
  t.scene.obstacle_voxels_W.resolution = block.resolution;
  for (const auto& c : block.centers_W) t.scene.obstacle_voxels_W.centers_W.push_back(t.X_WS * c);
  return t;
}

// The scene with only the table (the bare scene of a cloud's plan).
GraspScene TableOnly(GraspScene s) {
  s.obstacles_W.erase(s.obstacles_W.begin());
  s.obstacle_voxels_W = {};
  return s;
}

}  // namespace

TEST(GraspTesterTest, ShortcutsGiveTheResultsOfEveryQueryAsked) {
  // The plan and its robust ranking with the exact shortcuts (root-box prefilter, bounded
  // contact distances, checks standing for their bare checks) and without: the same grasps,
  // bit for bit.
  const TableScene t = CanOnATiltedTable();
  PlannerOptions fast;
  fast.tester.compute_volume = false;
  fast.generation.support = SupportPlane{t.X_WS.translation(), t.X_WS.linear().col(2)};
  PlannerOptions slow = fast;
  slow.tester.shortcuts = false;
  const ObjectPlan a = PlanObject("can", {t.body}, Barrett(), t.scene, fast);
  const ObjectPlan b = PlanObject("can", {t.body}, Barrett(), t.scene, slow);
  ASSERT_EQ(a.ranked.size(), b.ranked.size());
  EXPECT_EQ(a.stats.discarded, b.stats.discarded);
  EXPECT_GT(a.stats.force_closure, 3);
  EXPECT_GT(a.stats.discarded.at("collision_at_start"), 0);
  for (size_t i = 0; i < a.ranked.size(); ++i) {
    ExpectSameResult(a.ranked[i], b.ranked[i], "rank " + std::to_string(i + 1));
  }
  // The check on a coarser can, its bare scene with the table only.
  const GraspScene check = CanOnATiltedTable(24).scene;
  ObjectPlan ra = a, rb = b;
  CrossCheckAndRank(Barrett(), check, "coarse", fast, &ra, TableOnly(check));
  CrossCheckAndRank(Barrett(), check, "coarse", slow, &rb, TableOnly(check));
  int bare_held = 0;
  for (size_t i = 0; i < ra.ranked.size(); ++i) {
    const std::string what = "rank " + std::to_string(i + 1);
    ExpectSameResult(ra.ranked[i], rb.ranked[i], what);
    const CrossCheck &ca = ra.checks[i], &cb = rb.checks[i];
    EXPECT_EQ(ca.outcome, cb.outcome) << what;
    EXPECT_EQ(ca.quality.epsilon, cb.quality.epsilon) << what;
    EXPECT_EQ(ca.bare_force_closure, cb.bare_force_closure) << what;
    EXPECT_EQ(ca.critical_contacts, cb.critical_contacts) << what;
    EXPECT_EQ(ca.shifted_holds, cb.shifted_holds) << what;
    EXPECT_EQ(ca.check_friction, cb.check_friction) << what;
    bare_held += ca.bare_force_closure;
  }
  EXPECT_GT(bare_held, 0);
}

TEST(GraspTesterTest, ARunThatDoesNotRestOnLeftOutObstaclesIsTheRunWithoutThem) {
  const TableScene t = CanOnATiltedTable();
  const GraspScene bare = TableOnly(t.scene);
  const std::optional<ObstaclesLeftOut> out = LeftOut(t.scene, bare);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->meshes, (std::vector<bool>{true, false}));
  EXPECT_TRUE(out->voxels);
  PlannerOptions options;
  options.tester.compute_volume = false;
  const ObjectPlan plan = PlanObject("can", {t.body}, Barrett(), t.scene, options);
  const GraspTester full(Barrett(), t.scene, options.tester);
  const GraspTester without(Barrett(), bare, options.tester);
  int same = 0, rested = 0, differs = 0;
  for (size_t i = 0; i < plan.candidates.size(); ++i) {
    const std::string what = "candidate " + std::to_string(i);
    bool same_without = false;
    const GraspResult r = full.Test(plan.candidates[i], *out, &same_without);
    ExpectSameResult(r, full.Test(plan.candidates[i]), what);
    const GraspResult w = without.Test(plan.candidates[i]);
    if (same_without) {
      ++same;
      ExpectSameResult(r, w, what);
    } else {
      ++rested;
      differs += r.outcome != w.outcome || r.X_WH.matrix() != w.X_WH.matrix();
    }
  }
  EXPECT_GT(same, 10);
  EXPECT_GT(differs, 0);  // the box and the voxels do stop some grasps
  EXPECT_GE(rested, differs);
  // Nothing left out: every run is its own.
  bool same_without = false;
  full.Test(plan.candidates[0], ObstaclesLeftOut{}, &same_without);
  EXPECT_TRUE(same_without);
  EXPECT_THROW(full.Test(plan.candidates[0], *out, nullptr), std::invalid_argument);
  EXPECT_THROW(full.Test(plan.candidates[0], ObstaclesLeftOut{{true, true, true}, false},
                         &same_without),
               std::invalid_argument);
}

TEST(GraspTesterTest, RememberedAnswersAndChainPosesGiveEveryRunsResult) {
  // Every candidate of a plan run alone with shortcuts (answers remembered per link pose, only
  // the closing finger's chain posed again) and without: the same result bit for bit, whatever
  // the outcome, and the same "rests on left-out obstacles" flag. Among them grasps that touch
  // with a proximal link and close the distal one alone (breakaway, its proximal link still).
  const TableScene t = CanOnATiltedTable();
  const GraspScene bare = TableOnly(t.scene);
  const std::optional<ObstaclesLeftOut> out = LeftOut(t.scene, bare);
  ASSERT_TRUE(out.has_value());
  PlannerOptions options;
  options.tester.compute_volume = false;
  options.generation.support = SupportPlane{t.X_WS.translation(), t.X_WS.linear().col(2)};
  const ObjectPlan plan = PlanObject("can", {t.body}, Barrett(), t.scene, options);
  TesterOptions plain = options.tester;
  plain.shortcuts = false;
  const GraspTester fast(Barrett(), t.scene, options.tester);
  const GraspTester slow(Barrett(), t.scene, plain);
  std::map<Outcome, int> outcomes;
  int breakaway = 0;
  for (size_t i = 0; i < plan.candidates.size(); ++i) {
    const std::string what = "candidate " + std::to_string(i);
    bool same_fast = false, same_slow = false;
    const GraspResult a = fast.Test(plan.candidates[i], *out, &same_fast);
    const GraspResult b = slow.Test(plan.candidates[i], *out, &same_slow);
    ExpectSameResult(a, b, what);
    EXPECT_EQ(same_fast, same_slow) << what;
    ++outcomes[a.outcome];
    // A finger whose distal joint closed further than its coupling (a third of the proximal
    // joint's travel) from the preshape broke away.
    const hand::HandModel& h = Barrett();
    const hand::HandState open = hand::StateFromDofs(h, h.Preshape(plan.candidates[i].preshape));
    for (const auto& f : h.fingers()) {
      const double dp = a.closed.q[f.proximal_joint] - open.q[f.proximal_joint];
      const double dd = a.closed.q[f.distal_joint] - open.q[f.distal_joint];
      breakaway += dd > f.distal_ratio * dp + 1e-3;
    }
  }
  EXPECT_GT(outcomes[Outcome::kEvaluated], 10);
  EXPECT_GT(outcomes[Outcome::kCollisionAtStart], 0);
  EXPECT_GT(breakaway, 0);
}

TEST(GraspTesterTest, LeftOutNamesTheObstaclesASmallerSceneLacks) {
  const GraspScene s = CanOnATiltedTable().scene;
  // Nothing left out.
  const auto none = LeftOut(s, s);
  ASSERT_TRUE(none.has_value());
  EXPECT_EQ(none->meshes, (std::vector<bool>{false, false}));
  EXPECT_FALSE(none->voxels);
  // The table left out, the box and the voxels kept.
  GraspScene no_table = s;
  no_table.obstacles_W.pop_back();
  const auto table = LeftOut(s, no_table);
  ASSERT_TRUE(table.has_value());
  EXPECT_EQ(table->meshes, (std::vector<bool>{false, true}));
  EXPECT_FALSE(table->voxels);
  // Not a smaller version of the scene: another object, material, centre, an obstacle moved or
  // added, the obstacles' order changed, other voxels.
  GraspScene other = s;
  other.object_W.vertices[0].x() += 1e-9;
  EXPECT_FALSE(LeftOut(s, other).has_value());
  other = s;
  other.object_material = "rubber";
  EXPECT_FALSE(LeftOut(s, other).has_value());
  other = s;
  other.center_W.z() += 0.01;
  EXPECT_FALSE(LeftOut(s, other).has_value());
  other = s;
  other.obstacles_W[1].vertices[0].z() += 0.01;
  EXPECT_FALSE(LeftOut(s, other).has_value());
  other = s;
  other.obstacles_W.push_back(model::TriangleMesh{});
  EXPECT_FALSE(LeftOut(s, other).has_value());
  other = s;
  std::swap(other.obstacles_W[0], other.obstacles_W[1]);
  EXPECT_FALSE(LeftOut(s, other).has_value());
  other = s;
  other.obstacle_voxels_W.centers_W.pop_back();
  EXPECT_FALSE(LeftOut(s, other).has_value());
}

}  // namespace
}  // namespace planning
