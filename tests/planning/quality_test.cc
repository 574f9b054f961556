#include "planning/quality.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "tests/common/test_util.h"

namespace planning {
namespace {

using Eigen::Vector3d;

// The exact hull's round-off on wrenches of norm ~1 (qhull and the fast path
// alike) is ~1e-15; analytic values are checked well above it.
constexpr double kAnalyticTol = 1e-12;
// The requirement for the fast path against the plain hull.
constexpr double kFastVsReferenceRel = 1e-9;
// Moving the contacts and c rigidly by a translation changes p - c only by
// round-off.
constexpr double kTranslationTol = 1e-12;

std::vector<Contact> SphereContacts6(double mu) {
  std::vector<Contact> cs;
  for (int a = 0; a < 3; ++a) {
    for (int s : {1, -1}) {
      const Vector3d p = s * Vector3d::Unit(a);
      cs.push_back({p, -p, mu});
    }
  }
  return cs;
}

QualityOptions UnitFrame(int edges = 8) {
  QualityOptions o;
  o.edges = edges;
  o.center = Vector3d::Zero();
  o.torque_scale = 1.0;
  return o;
}

// Support of the wrench set along u: max_ij u . w_ij.
double Support(const std::vector<Wrench>& w, const Wrench& u) {
  double h = -HUGE_VAL;
  for (const Wrench& x : w) h = std::max(h, u.dot(x));
  return h;
}

// Support along u of the grasp with circular (exact Coulomb) cones.
double CircularSupport(const std::vector<Contact>& cs, const Vector3d& c,
                       double rho, const Wrench& u) {
  double h = -HUGE_VAL;
  for (const Contact& k : cs) {
    const Vector3d n = k.nhat_W.normalized();
    const Vector3d r = (k.p_W - c) / rho;
    // u . [f; r x f] = f . g with g = u_f + u_t x r; over the disc of forces
    // n + mu t (|t| = 1, t orthogonal to n) its maximum is g . n + mu |g_t|.
    const Vector3d g = u.head<3>() + u.tail<3>().cross(r);
    const Vector3d g_tangent = g - g.dot(n) * n;
    h = std::max(h, g.dot(n) + k.friction * g_tangent.norm());
  }
  return h;
}

// The largest |p - c| / rho.
double LargestArm(const std::vector<Contact>& cs, const Vector3d& c,
                  double rho) {
  double r = 0;
  for (const Contact& k : cs) r = std::max(r, (k.p_W - c).norm() / rho);
  return r;
}

// Contacts spread over a sphere of radius 5 cm with normals roughly inward,
// sometimes several on one "face" (same normal) as a link flat on a box gives.
std::vector<Contact> RandomGrasp(std::mt19937& rng, int n, double mu) {
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Contact> cs;
  while (static_cast<int>(cs.size()) < n) {
    Vector3d p(gauss(rng), gauss(rng), gauss(rng));
    p = 0.05 * p.normalized();
    const Vector3d noise(gauss(rng), gauss(rng), gauss(rng));
    const Vector3d nhat = (-p.normalized() + 0.3 * noise).normalized();
    cs.push_back({p, nhat, mu});
    if (static_cast<int>(cs.size()) < n && unit(rng) < 0.2) {
      // A second contact on the same face: same normal, shifted in its plane.
      Vector3d t1, t2;
      FrictionTangents(nhat, &t1, &t2);
      cs.push_back({p + 0.01 * t1 - 0.005 * t2, nhat, mu});
    }
  }
  return cs;
}

TEST(FrictionTangentsTest, FollowWorldAxisRuleAndAreRightHanded) {
  Vector3d t1, t2;
  // n = +x: y and z tie at |n . a| = 0; y comes first: t1 = x cross y = z.
  FrictionTangents(Vector3d::UnitX(), &t1, &t2);
  EXPECT_TRUE(testing_util::CompareMatrices(t1, Vector3d::UnitZ(), 0));
  EXPECT_TRUE(testing_util::CompareMatrices(t2, -Vector3d::UnitY(), 0));
  // n = +z: x first: t1 = z cross x = y, t2 = z cross y = -x.
  FrictionTangents(Vector3d::UnitZ(), &t1, &t2);
  EXPECT_TRUE(testing_util::CompareMatrices(t1, Vector3d::UnitY(), 0));
  EXPECT_TRUE(testing_util::CompareMatrices(t2, -Vector3d::UnitX(), 0));
  std::mt19937 rng(1);
  std::normal_distribution<double> gauss;
  for (int i = 0; i < 100; ++i) {
    const Vector3d n =
        Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    FrictionTangents(n, &t1, &t2);
    EXPECT_NEAR(t1.norm(), 1, kAnalyticTol);
    EXPECT_NEAR(t2.norm(), 1, kAnalyticTol);
    EXPECT_NEAR(t1.dot(n), 0, kAnalyticTol);
    EXPECT_TRUE(testing_util::CompareMatrices(t1.cross(t2), n, kAnalyticTol));
  }
}

TEST(GraspWrenchesTest, EdgesHaveUnitNormalPartAndScaledTorque) {
  const Contact k{Vector3d(0.1, 0.02, -0.03), Vector3d(0, 0, -2), 0.4};
  const Vector3d c(0.01, 0, 0.02);
  const double rho = 0.2;
  const std::vector<Wrench> w = GraspWrenches({k}, 8, c, rho);
  ASSERT_EQ(w.size(), 8u);
  const Vector3d n(0, 0, -1);
  for (int j = 0; j < 8; ++j) {
    const Vector3d f = w[j].head<3>();
    EXPECT_NEAR(f.dot(n), 1, kAnalyticTol);
    EXPECT_NEAR((f - n).norm(), 0.4, kAnalyticTol);
    EXPECT_TRUE(testing_util::CompareMatrices(
        w[j].tail<3>(), (k.p_W - c).cross(f) / rho, kAnalyticTol));
  }
  // theta_0 = 0 lies along t1: n = -z, least |n . a| is x: t1 = -z cross x =
  // -y.
  EXPECT_TRUE(testing_util::CompareMatrices(
      w[0].head<3>(), Vector3d(0, -0.4, -1), kAnalyticTol));
  EXPECT_THROW_MESSAGE(GraspWrenches({k}, 8, c, 0.0), "torque_scale");
  EXPECT_THROW_MESSAGE(
      GraspWrenches({Contact{Vector3d::Zero(), Vector3d::Zero(), 0.1}}, 8, c,
                    1),
      "contact 0: normal is zero");
}

TEST(QualityTest, TwoOpposedFrictionlessContactsHaveNoClosure) {
  const std::vector<Contact> cs = {{Vector3d(1, 0, 0), Vector3d(-1, 0, 0), 0},
                                   {Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0}};
  for (const QualityResult& r : {EvaluateQuality(cs, UnitFrame()),
                                 EvaluateQualityReference(cs, UnitFrame())}) {
    EXPECT_FALSE(r.force_closure) << r.ToString();
    EXPECT_EQ(r.epsilon, 0);
    EXPECT_EQ(r.volume, 0);
    EXPECT_FALSE(r.reason.empty());
  }
  // Reference: qhull itself refuses two distinct points; its error is caught.
  EXPECT_NE(EvaluateQualityReference(cs, UnitFrame()).reason.find("qhull"),
            std::string::npos);
}

// docs/quality.md derives it: along the pure torque u = [0; (1,1,1)/sqrt 3]
// every contact's best edge gives mu |u_t x e| = mu sqrt(2/3) = 1/sqrt 6 (the
// octagon has edges on the diagonals), and the six such wrenches average to
// u / sqrt 6, so that hyperplane is a facet through the nearest point.
TEST(QualityTest, SixContactsOnSphereGiveOneOverSqrtSix) {
  const std::vector<Contact> cs = SphereContacts6(0.5);
  const double expected = 1 / std::sqrt(6.0);
  for (const QualityResult& r : {EvaluateQuality(cs, UnitFrame()),
                                 EvaluateQualityReference(cs, UnitFrame())}) {
    ASSERT_TRUE(r.force_closure) << r.ToString();
    EXPECT_NEAR(r.epsilon, expected, kAnalyticTol) << r.ToString();
    // The weakest wrench is a pure torque about a body diagonal.
    EXPECT_NEAR(r.weakest.head<3>().norm(), 0, 1e-9) << r.ToString();
    for (int k = 3; k < 6; ++k) {
      EXPECT_NEAR(std::abs(r.weakest[k]), 1 / std::sqrt(3.0), 1e-9)
          << r.ToString();
    }
  }
  // The witness on its own, from the wrenches.
  Wrench u;
  u << 0, 0, 0, 1, 1, 1;
  u /= std::sqrt(3.0);
  EXPECT_NEAR(Support(GraspWrenches(cs, 8, Vector3d::Zero(), 1), u), expected,
              kAnalyticTol);
  // With 4 edges (on the axes only) the diagonal edges are gone:
  // 1/(2 sqrt 3) = mu / sqrt 3.
  EXPECT_NEAR(EvaluateQuality(cs, UnitFrame(4)).epsilon, 0.5 / std::sqrt(3.0),
              kAnalyticTol);
}

// Three contacts at +x, +y, +z of the unit sphere, normals to the centre.
// Along the pure force u = [1,1,1; 0,0,0]/sqrt 3 each contact's best edge
// (the diagonal (e_j + e_k)/sqrt 2 of its octagon) gives (mu sqrt 2 - 1)/sqrt
// 3: below mu = 1/sqrt 2 every wrench lies beyond the origin along -u (no
// closure); above it that support bounds epsilon from above.
TEST(QualityTest, ThreeOctantContactsCloseOnlyAboveFrictionThreshold) {
  auto octant = [](double mu) {
    std::vector<Contact> cs;
    for (int a = 0; a < 3; ++a)
      cs.push_back({Vector3d::Unit(a), -Vector3d::Unit(a), mu});
    return cs;
  };
  Wrench u = Wrench::Zero();
  u.head<3>() = Vector3d::Ones() / std::sqrt(3.0);
  const double threshold = 1 / std::sqrt(2.0);
  for (double mu : {0.3, 0.6, 0.7, threshold * (1 - 1e-6)}) {
    const std::vector<Contact> cs = octant(mu);
    EXPECT_NEAR(Support(GraspWrenches(cs, 8, Vector3d::Zero(), 1), u),
                (mu * std::sqrt(2.0) - 1) / std::sqrt(3.0), kAnalyticTol);
    for (const QualityResult& r : {EvaluateQuality(cs, UnitFrame()),
                                   EvaluateQualityReference(cs, UnitFrame())}) {
      EXPECT_FALSE(r.force_closure) << "mu " << mu << "\n" << r.ToString();
    }
  }
  for (double mu : {threshold * (1 + 1e-4), 0.72, 1.0, 1.5}) {
    const std::vector<Contact> cs = octant(mu);
    const double bound = (mu * std::sqrt(2.0) - 1) / std::sqrt(3.0);
    const QualityResult fast = EvaluateQuality(cs, UnitFrame());
    const QualityResult ref = EvaluateQualityReference(cs, UnitFrame());
    ASSERT_TRUE(fast.force_closure) << "mu " << mu << "\n" << fast.ToString();
    ASSERT_TRUE(ref.force_closure) << "mu " << mu << "\n" << ref.ToString();
    EXPECT_GT(fast.epsilon, 0);
    EXPECT_LE(fast.epsilon, bound + kAnalyticTol);
    EXPECT_NEAR(fast.epsilon, ref.epsilon, kFastVsReferenceRel * ref.epsilon);
  }
}

TEST(QualityTest, CollinearContactsSpanOnlyFiveDimensions) {
  // Every wrench has zero torque about the line through the contacts.
  const std::vector<Contact> cs = {
      {Vector3d(1, 0, 0), Vector3d(-1, 0, 0), 0.5},
      {Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.5},
      {Vector3d(0.2, 0, 0), Vector3d(0, 1, 0), 0.5}};
  const QualityResult fast = EvaluateQuality(cs, UnitFrame());
  EXPECT_FALSE(fast.force_closure);
  EXPECT_NE(fast.reason.find("5-dimensional"), std::string::npos)
      << fast.ToString();
  EXPECT_FALSE(EvaluateQualityReference(cs, UnitFrame()).force_closure);
}

TEST(QualityTest, DegenerateInputGivesReasonNotCrash) {
  const Contact good{Vector3d(1, 0, 0), Vector3d(-1, 0, 0), 0.5};
  const double nan = std::nan("");
  struct Case {
    std::vector<Contact> contacts;
    std::string reason;  // regex
  };
  const std::vector<Case> cases = {
      {{}, "fewer than 2 contacts \\(0\\)"},
      {{good}, "fewer than 2 contacts \\(1\\)"},
      {{good, {Vector3d(0, 1, 0), Vector3d(nan, 0, 0), 0.5}},
       "contact 1: normal is not finite"},
      {{good, {Vector3d(0, 1, 0), Vector3d::Zero(), 0.5}},
       "contact 1: normal is zero"},
      {{{Vector3d(nan, 1, 0), Vector3d(0, 1, 0), 0.5}, good},
       "contact 0: position is not finite"},
      {{good, {Vector3d(0, 1, 0), Vector3d(0, -1, 0), -0.1}},
       "contact 1: friction must be"},
      {{good, {Vector3d(0, 1, 0), Vector3d(0, -1, 0), nan}},
       "contact 1: friction must be"},
      {{good, good}, "all contacts coincide|torque reference|span only"},
  };
  for (const Case& c : cases) {
    for (const QualityResult& r :
         {EvaluateQuality(c.contacts, QualityOptions{}),
          EvaluateQualityReference(c.contacts, QualityOptions{})}) {
      EXPECT_FALSE(r.force_closure);
      EXPECT_EQ(r.epsilon, 0);
      EXPECT_TRUE(std::regex_search(r.reason, std::regex(c.reason)))
          << r.reason << " !~ " << c.reason;
    }
  }
  // All contacts at c: the default torque scale would be 0.
  QualityOptions at_origin;
  at_origin.center = Vector3d::Zero();
  const std::vector<Contact> coincident = {
      {Vector3d::Zero(), Vector3d(1, 0, 0), 0.5},
      {Vector3d::Zero(), Vector3d(-1, 0, 0), 0.5}};
  EXPECT_NE(
      EvaluateQuality(coincident, at_origin).reason.find("torque reference"),
      std::string::npos);
}

TEST(QualityTest, InvalidOptionsThrow) {
  const std::vector<Contact> cs = SphereContacts6(0.5);
  QualityOptions o;
  o.edges = 2;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("edges"), std::string::npos);
  EXPECT_THROW_MESSAGE(EvaluateQuality(cs, o),
                       "edges must be in \\[3, 1024\\]; got 2");
  o = QualityOptions{};
  o.torque_scale = -1;
  EXPECT_THROW_MESSAGE(EvaluateQualityReference(cs, o),
                       "torque_scale .* got -1");
  o = QualityOptions{};
  o.center = Vector3d(0, std::nan(""), 0);
  EXPECT_THROW_MESSAGE(EvaluateQuality(cs, o), "center must be finite");
  EXPECT_TRUE(QualityOptions{}.IsValid(nullptr));
}

TEST(QualityTest, DefaultFrameIsContactMeanAndFarthestContact) {
  // Sphere contacts: mean = 0, farthest = 1, the same as the explicit frame.
  const std::vector<Contact> cs = SphereContacts6(0.5);
  EXPECT_NEAR(EvaluateQuality(cs, QualityOptions{}).epsilon, 1 / std::sqrt(6.0),
              kAnalyticTol);
  // Scaling the object leaves epsilon unchanged under the default rho.
  std::vector<Contact> big = cs;
  for (Contact& c : big) c.p_W *= 3.0;
  EXPECT_NEAR(EvaluateQuality(big, QualityOptions{}).epsilon,
              1 / std::sqrt(6.0), kAnalyticTol);
}

TEST(QualityTest, EpsilonUnchangedWhenContactsAndCentreTranslate) {
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss;
  int closures = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Contact> cs = RandomGrasp(rng, 4 + trial % 6, 0.6);
    const Vector3d center(0.001, -0.002, 0.003);
    QualityOptions o;
    o.center = center;
    o.torque_scale = 0.06;
    o.compute_volume = false;
    const QualityResult before = EvaluateQuality(cs, o);
    const Vector3d t(gauss(rng), gauss(rng), gauss(rng));
    for (Contact& c : cs) c.p_W += t;
    o.center = Vector3d(center + t);
    const QualityResult after = EvaluateQuality(cs, o);
    EXPECT_EQ(before.force_closure, after.force_closure);
    EXPECT_NEAR(after.epsilon, before.epsilon, kTranslationTol);
    closures += before.force_closure;
  }
  EXPECT_GT(closures, 20);  // the property was tested on real closures
}

// A rotation turns each cone's octagon relative to the world axes that fix its
// tangents, so epsilon moves, but only within the bound of the polygonal cone:
// eps_m <= eps_circular <= eps_m + mu sqrt(1 + r^2) (1 - cos(pi/m)) with r the
// largest |p - c| / rho (docs/quality.md), and eps_circular is invariant.
TEST(QualityTest, EpsilonUnderRotationStaysWithinConeApproximationBound) {
  std::mt19937 rng(4);
  std::normal_distribution<double> gauss;
  int moved = 0;
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<Contact> cs = RandomGrasp(rng, 5 + trial % 5, 0.7);
    QualityOptions o;
    o.center = Vector3d::Zero();
    o.torque_scale = 0.05;
    o.compute_volume = false;
    const QualityResult before = EvaluateQuality(cs, o);
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng))
            .normalized()
            .toRotationMatrix();
    const Vector3d t(0.3, -0.1, 0.2);
    for (Contact& c : cs) {
      c.p_W = R * c.p_W + t;
      c.nhat_W = R * c.nhat_W;
    }
    o.center = t;
    const QualityResult after = EvaluateQuality(cs, o);
    const double r = LargestArm(cs, Vector3d::Zero(), 0.05);
    const double bound = 0.7 * std::sqrt(1 + r * r) * (1 - std::cos(M_PI / 8));
    EXPECT_NEAR(after.epsilon, before.epsilon, bound + kAnalyticTol);
    moved += std::abs(after.epsilon - before.epsilon) > 1e-9;
  }
  EXPECT_GT(moved, 0);  // the tangent convention does depend on the world axes
}

TEST(QualityTest, EpsilonDoesNotDecreaseAsFrictionGrows) {
  std::mt19937 rng(5);
  QualityOptions o;
  o.compute_volume = false;
  int rises = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Contact> cs = RandomGrasp(rng, 3 + trial % 6, 0);
    double previous = 0;
    for (double mu : {0.0, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5, 2.0}) {
      for (Contact& c : cs) c.friction = mu;
      const QualityResult r = EvaluateQuality(cs, o);
      // The larger octagon contains the smaller one (same edge angles).
      EXPECT_GE(r.epsilon, previous - kAnalyticTol) << "mu " << mu;
      rises += r.epsilon > previous + 1e-6;
      previous = r.epsilon;
    }
  }
  EXPECT_GT(rises, 40);  // epsilon did change along the way
}

// eps_m grows with m = 4, 8, ..., 64 (each octagon's edges are among the next
// one's), never passes the circular cone's support along any direction, and
// stays within mu sqrt(1 + r^2) (1 - cos(pi/m)) of it.
TEST(QualityTest, EpsilonConvergesAsEdgesGrow) {
  std::mt19937 rng(6);
  int checked = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const double mu = 0.5;
    const std::vector<Contact> cs = RandomGrasp(rng, 4 + trial % 4, mu);
    const Vector3d c = Vector3d::Zero();
    const double rho = 0.05;
    std::vector<QualityResult> results;
    for (int m : {4, 8, 16, 32, 64}) {
      QualityOptions o;
      o.edges = m;
      o.center = c;
      o.torque_scale = rho;
      o.compute_volume = false;
      results.push_back(EvaluateQuality(cs, o));
    }
    if (!results.back().force_closure) continue;
    ++checked;
    double upper = HUGE_VAL;  // the circular epsilon is below every support
    for (const QualityResult& r : results) {
      if (r.force_closure)
        upper = std::min(upper, CircularSupport(cs, c, rho, r.weakest));
    }
    for (size_t i = 0; i < results.size(); ++i) {
      const int m = 4 << i;
      const double r = LargestArm(cs, c, rho);
      const double bound = mu * std::sqrt(1 + r * r) * (1 - std::cos(M_PI / m));
      EXPECT_LE(results[i].epsilon, upper + kAnalyticTol) << "m " << m;
      EXPECT_GE(results[i].epsilon, upper - bound - kAnalyticTol) << "m " << m;
      if (i > 0) {
        EXPECT_GE(results[i].epsilon, results[i - 1].epsilon - kAnalyticTol);
      }
    }
  }
  EXPECT_GE(checked, 4);
}

TEST(QualityTest, CoincidentContactsMergeWithoutChangingTheHull) {
  std::mt19937 rng(8);
  int closures = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<Contact> cs = RandomGrasp(rng, 5 + trial % 3, 0.6);
    std::vector<Contact> doubled = cs;
    for (Contact c : cs) {
      c.friction = 0.3;  // a weaker cone at the same place lies inside
      doubled.push_back(c);
    }
    QualityOptions o;
    o.center = Vector3d::Zero();
    o.torque_scale = 0.05;
    const QualityResult ref = EvaluateQualityReference(cs, o);
    const QualityResult fast = EvaluateQuality(doubled, o);
    ASSERT_EQ(fast.force_closure, ref.force_closure) << fast.ToString();
    if (!ref.force_closure) continue;
    ++closures;
    EXPECT_NEAR(fast.epsilon, ref.epsilon, kFastVsReferenceRel * ref.epsilon);
    EXPECT_NEAR(fast.volume, ref.volume, kFastVsReferenceRel * ref.volume);
    // Only the original cones' wrenches were built.
    EXPECT_NE(
        fast.method.find(" of " + std::to_string(8 * cs.size()) + " wrenches"),
        std::string::npos)
        << fast.method;
  }
  EXPECT_GT(closures, 3);
}

TEST(QualityTest, FastPathMatchesReferenceOnRandomGrasps) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> mu_dist(0.05, 1.2);
  std::normal_distribution<double> gauss;
  int closures = 0, fallbacks = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 3 + trial % 8;  // 3..10 contacts, as a Barrett grasp gives
    double mu = mu_dist(rng);
    if (trial % 17 == 0) mu = 0;  // frictionless grasps too
    const std::vector<Contact> cs = RandomGrasp(rng, n, mu);
    QualityOptions o;
    o.edges = (trial % 5 == 0) ? 4 + trial % 9 : 8;
    o.lift_direction = Vector3d(gauss(rng), gauss(rng), gauss(rng));
    if (trial % 3 == 0) o.compute_volume = false;  // the lift completes the hull itself
    const QualityResult fast = EvaluateQuality(cs, o);
    const QualityResult ref = EvaluateQualityReference(cs, o);
    const std::string info = "trial " + std::to_string(trial) + "\nfast:\n" +
                             fast.ToString() + "reference:\n" + ref.ToString();
    ASSERT_EQ(fast.force_closure, ref.force_closure) << info;
    fallbacks += fast.method.find("fell back") != std::string::npos;
    if (!ref.force_closure) continue;
    ++closures;
    EXPECT_NEAR(fast.epsilon, ref.epsilon, kFastVsReferenceRel * ref.epsilon)
        << info;
    EXPECT_NEAR(fast.volume, ref.volume, kFastVsReferenceRel * ref.volume)
        << info;
    EXPECT_GT(ref.lift, 0) << info;  // inside a closure's hull the ray leaves at a positive s
    EXPECT_NEAR(fast.lift, ref.lift, kFastVsReferenceRel * ref.lift) << info;
    // The fast path's weakest direction attains the exact minimum of the
    // support (ties may pick another facet than qhull's).
    Vector3d c = Vector3d::Zero();
    for (const Contact& k : cs) c += k.p_W / static_cast<double>(cs.size());
    double rho = 0;
    for (const Contact& k : cs) rho = std::max(rho, (k.p_W - c).norm());
    EXPECT_NEAR(Support(GraspWrenches(cs, o.edges, c, rho), fast.weakest),
                ref.epsilon, kFastVsReferenceRel * ref.epsilon)
        << info;
  }
  EXPECT_GT(closures, 60);
  EXPECT_EQ(fallbacks, 0);
}

// The bits of a double, so that equal values compare equal only bit for bit.
uint64_t Bits(double x) {
  uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(QualityTest, LiftOfAPinchIsTheFriction) {
  // Contacts across a box's four sides at the centre's height: with the friction tangent t1 = z
  // (FrictionTangents), an edge of each cone points up, and a grip shared among them lifts mu per
  // newton with the torques balanced. Two of them alone cannot resist a torque about their line:
  // no closure, no lift.
  for (double mu : {0.2, 0.5, 1.0}) {
    const std::vector<Contact> cs = {{Vector3d(0.04, 0, 0), Vector3d(-1, 0, 0), mu},
                                     {Vector3d(-0.04, 0, 0), Vector3d(1, 0, 0), mu}};
    QualityOptions o = UnitFrame();
    o.torque_scale = 0.04;
    o.lift_direction = Vector3d(0, 0, 2);  // normalised
    std::vector<Contact> four = cs;
    four.push_back({Vector3d(0, 0.04, 0), Vector3d(0, -1, 0), mu});
    four.push_back({Vector3d(0, -0.04, 0), Vector3d(0, 1, 0), mu});
    for (const QualityResult& r : {EvaluateQuality(four, o), EvaluateQualityReference(four, o)}) {
      ASSERT_TRUE(r.force_closure) << r.ToString();
      EXPECT_NEAR(r.lift, mu, kAnalyticTol) << r.ToString();
    }
    EXPECT_EQ(EvaluateQuality(cs, o).lift, 0);  // no closure, no lift
  }
}

TEST(QualityTest, LiftOfAStandingConesSideIsMuCosMinusSin) {
  // Three contacts at 120° on the side of an upright cone of half-angle a, at the centre's
  // height: a contact pressing with N pushes it down by N sin a and friction lifts it by at most
  // mu N cos a along the slope; the m-edge cone reaches cos(pi / m) of that friction at worst.
  const double a = 11 * M_PI / 180, mu = 0.3, r = 0.03;
  for (int edges : {8, 64}) {
    std::vector<Contact> cs;
    for (int k = 0; k < 3; ++k) {
      const double phi = 2 * M_PI * k / 3 + 0.1;
      const Vector3d radial(std::cos(phi), std::sin(phi), 0);
      cs.push_back({r * radial, -std::cos(a) * radial - std::sin(a) * Vector3d::UnitZ(), mu});
    }
    QualityOptions o = UnitFrame(edges);
    o.torque_scale = r;
    o.lift_direction = Vector3d::UnitZ();
    const QualityResult q = EvaluateQuality(cs, o);
    ASSERT_TRUE(q.force_closure) << q.ToString();
    const double exact = mu * std::cos(a) - std::sin(a);
    EXPECT_LE(q.lift, exact + kAnalyticTol) << q.ToString();
    EXPECT_GE(q.lift, mu * std::cos(M_PI / edges) * std::cos(a) - std::sin(a) - kAnalyticTol)
        << q.ToString();
    EXPECT_NEAR(EvaluateQualityReference(cs, o).lift, q.lift, kFastVsReferenceRel * q.lift);
  }
}

TEST(QualityTest, AbsDeterminantIsEigensBitForBit) {
  // The volume sums internal::AbsDeterminant() over the hull's facets where
  // it summed std::abs(A.determinant()); the volume stays the same bits only
  // if every term does. Gaussian matrices, small integers (tied and zero
  // pivots, singular matrices), entries over 12 decades, and a dependent
  // column.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss;
  std::uniform_int_distribution<int> small(-3, 3);
  int differ = 0, zero = 0;
  const int kMatrices = 200000;
  for (int trial = 0; trial < kMatrices; ++trial) {
    Eigen::Matrix<double, 6, 6> A;
    for (int c = 0; c < 6; ++c) {
      for (int r = 0; r < 6; ++r) {
        switch (trial % 4) {
          case 0: A(r, c) = gauss(rng); break;
          case 1: A(r, c) = small(rng); break;
          case 2: A(r, c) = small(rng) == 0 ? 0.0 : 1e-3 * gauss(rng); break;
          default: A(r, c) = gauss(rng) * std::pow(10.0, 2 * small(rng));
        }
      }
    }
    if (trial % 8 == 7) A.col(2) = A.col(0) + 0.5 * A.col(1);
    const double eigen = std::abs(A.determinant());
    const double ours = internal::AbsDeterminant(A);
    zero += eigen == 0;
    if (Bits(ours) != Bits(eigen)) {
      ++differ;
      ADD_FAILURE() << "trial " << trial << ": " << ours << " against Eigen's "
                    << eigen << " for\n"
                    << A;
      if (differ > 5) break;
    }
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(zero, 100);  // exactly singular ones were there
}

TEST(QualityTest, CompletedHullVolumeMatchesReferenceOnLargeHulls) {
  // Many contacts and edges: hulls of thousands of facets, so the completion
  // compacts its list of alive facets many times.
  std::mt19937 rng(23);
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const std::vector<Contact> cs = RandomGrasp(rng, 8 + trial % 5, 0.6);
    QualityOptions o;
    o.edges = 12 + 2 * (trial % 3);
    const QualityResult fast = EvaluateQuality(cs, o);
    const QualityResult ref = EvaluateQualityReference(cs, o);
    ASSERT_EQ(fast.force_closure, ref.force_closure) << trial;
    if (!ref.force_closure) continue;
    ASSERT_NE(fast.method.find("volume from the completed hull"),
              std::string::npos)
        << fast.method;
    EXPECT_NEAR(fast.volume, ref.volume, kFastVsReferenceRel * ref.volume)
        << "trial " << trial << "\n"
        << fast.ToString() << ref.ToString();
    ++checked;
  }
  EXPECT_GT(checked, 6);
}

// x as printf's "%.17g": enough digits to paste into a test.
std::string Num17(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

// HasForceClosure() must say what EvaluateQuality() says: the planner's
// friction search and critical-contact counts rest on it. Checked on random
// grasps (with and without a given frame, several edge counts), at frictions a
// bisection drives to the edge of closure (epsilon within ~1e-12 of 0, where
// an early stop that trusted round-off would answer wrongly), on subsets of
// the contacts (as CriticalContacts asks), and on degenerate input. The one
// exception (docs/quality.md): EvaluateQuality()'s polytope proves closure,
// then fails, and its qhull fallback says "no closure"; HasForceClosure()
// stopped at the proof.
TEST(QualityTest, HasForceClosureIsEvaluateQualitysForceClosure) {
  int holds = 0, fails = 0, near_edge = 0, proven_over_fallback = 0;
  const auto check = [&](const std::vector<Contact>& cs,
                         const QualityOptions& o, const std::string& what) {
    const QualityResult full = EvaluateQuality(cs, o);
    std::string text = what + "\n" + full.ToString();
    for (const Contact& c : cs) text += c.ToString() + "\n";
    const bool fast = HasForceClosure(cs, o);
    if (fast != full.force_closure) {
      EXPECT_TRUE(fast && full.method.find("fell back") != std::string::npos)
          << text;
      ++proven_over_fallback;
    }
    ++(full.force_closure ? holds : fails);
    if (full.force_closure && full.epsilon < 1e-9) ++near_edge;
  };
  const auto with_friction = [](std::vector<Contact> cs, double mu) {
    for (Contact& c : cs) c.friction = mu;
    return cs;
  };
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> mu_dist(0, 1.2);
  for (int trial = 0; trial < 120; ++trial) {
    const std::string name = "trial " + std::to_string(trial);
    const std::vector<Contact> cs = RandomGrasp(rng, 2 + trial % 9, 0);
    QualityOptions o;
    o.edges = (trial % 4 == 0) ? 3 + trial % 7 : 8;
    if (trial % 3 == 0) {
      o.center = Vector3d(0.01, -0.005, 0.002);
      o.torque_scale = 0.07;
    }
    for (double mu : {0.0, 0.2, mu_dist(rng), 1.0}) {
      check(with_friction(cs, mu), o, name + ", mu " + std::to_string(mu));
    }
    // The friction at which closure starts, to ~1e-13, and both sides of it.
    if (!EvaluateQuality(with_friction(cs, 2.0), o).force_closure) continue;
    double lo = 0, hi = 2.0;
    for (int step = 0; step < 44; ++step) {
      const double mid = 0.5 * (lo + hi);
      (EvaluateQuality(with_friction(cs, mid), o).force_closure ? hi : lo) =
          mid;
    }
    for (double mu : {lo, hi, std::nextafter(hi, 3.0), hi * (1 + 1e-9)}) {
      check(with_friction(cs, mu), o, name + ", edge mu " + Num17(mu));
    }
    // Every contact left out in turn, at the edge and well above it.
    for (double mu : {hi, std::min(2.0, 1.5 * hi)}) {
      const std::vector<Contact> all = with_friction(cs, mu);
      for (size_t k = 0; k < all.size(); ++k) {
        std::vector<Contact> others = all;
        others.erase(others.begin() + static_cast<long>(k));
        check(others, o, name + ", without contact " + std::to_string(k));
      }
    }
  }
  // Degenerate and analytic grasps.
  const double nan = std::nan("");
  const Contact good{Vector3d(1, 0, 0), Vector3d(-1, 0, 0), 0.5};
  const std::vector<std::vector<Contact>> odd = {
      {},
      {good},
      {good, {Vector3d(0, 1, 0), Vector3d(nan, 0, 0), 0.5}},
      {good, {Vector3d(0, 1, 0), Vector3d::Zero(), 0.5}},
      {{Vector3d(nan, 1, 0), Vector3d(0, 1, 0), 0.5}, good},
      {good, {Vector3d(0, 1, 0), Vector3d(0, -1, 0), -0.1}},
      {good, good},
      {{Vector3d(1, 0, 0), Vector3d(-1, 0, 0), 0},
       {Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0}},
      {{Vector3d(1, 0, 0), Vector3d(-1, 0, 0), 0.5},
       {Vector3d(-1, 0, 0), Vector3d(1, 0, 0), 0.5},
       {Vector3d(0.2, 0, 0), Vector3d(0, 1, 0), 0.5}},
      SphereContacts6(0),
      SphereContacts6(0.5),
  };
  for (size_t i = 0; i < odd.size(); ++i) {
    check(odd[i], QualityOptions{}, "odd case " + std::to_string(i));
    check(odd[i], UnitFrame(), "odd case " + std::to_string(i) + ", unit frame");
  }
  for (double mu : {0.3, 0.7071067811865, 0.70710678118655, 0.7071067811866,
                    0.72, 1.5}) {
    std::vector<Contact> octant;
    for (int a = 0; a < 3; ++a)
      octant.push_back({Vector3d::Unit(a), -Vector3d::Unit(a), mu});
    check(octant, UnitFrame(), "octant, mu " + Num17(mu));
  }
  // The comparison saw both answers, and grasps at the edge of closure.
  EXPECT_GT(holds, 400);
  EXPECT_GT(fails, 400);
  EXPECT_GT(near_edge, 20);
  EXPECT_LE(proven_over_fallback * 1000, holds + fails);
  QualityOptions bad;
  bad.edges = 2;
  EXPECT_THROW_MESSAGE(HasForceClosure(SphereContacts6(0.5), bad),
                       "edges must be in \\[3, 1024\\]; got 2");
}

}  // namespace
}  // namespace planning
