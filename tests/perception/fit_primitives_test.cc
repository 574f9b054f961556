#include "perception/fit_primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "model/pose.h"
#include "tests/common/test_util.h"
#include "tests/perception/single_view.h"

namespace perception {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using test::Place;
using test::RenderSingleView;
using test::SingleView;
using test::ViewSpec;

constexpr double kDeg = M_PI / 180.0;
// The targets for single views at Kinect noise (medians over poses).
constexpr double kCentreTol = 0.005;  // m
constexpr double kAxisTolDeg = 3.0;   // deg
constexpr double kRadiusTol = 0.05;   // relative (box: every side)
constexpr double kHeightTol = 0.10;   // relative: the hidden bottom edge, the rim's normals

Matrix3d Yaw(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }

struct Errors {
  bool type_ok = false;
  double centre = 0, axis_deg = 0, radius = 0, height = 0;
};

double AxisAngleDeg(const Vector3d& a, const Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) / kDeg;
}

// Errors of `fit` against `truth` (both in C). Axes compared up to sign; a box's axes and sides
// are matched to the nearest true axis.
Errors Compare(const model::Primitive& fit, const model::Primitive& truth) {
  Errors e;
  e.type_ok = fit.shape.index() == truth.shape.index();
  e.centre = (fit.X_WP.translation() - truth.X_WP.translation()).norm();
  if (!e.type_ok) return e;
  const Matrix3d Rf = fit.X_WP.linear(), Rt = truth.X_WP.linear();
  if (const auto* s = std::get_if<model::Sphere>(&truth.shape)) {
    e.radius = std::abs(std::get<model::Sphere>(fit.shape).radius() / s->radius() - 1);
  } else if (const auto* c = std::get_if<model::Cylinder>(&truth.shape)) {
    const auto& f = std::get<model::Cylinder>(fit.shape);
    e.axis_deg = AxisAngleDeg(Rf.col(2), Rt.col(2));
    e.radius = std::abs(f.radius() / c->radius() - 1);
    e.height = std::abs(f.height() / c->height() - 1);
  } else if (const auto* k = std::get_if<model::Cone>(&truth.shape)) {
    const auto& f = std::get<model::Cone>(fit.shape);
    e.axis_deg = std::acos(std::clamp(Rf.col(2).dot(Rt.col(2)), -1.0, 1.0)) / kDeg;  // signed
    e.radius = std::abs(f.radius() / k->radius() - 1);
    e.height = std::abs(f.height() / k->height() - 1);
  } else if (const auto* b = std::get_if<model::Box>(&truth.shape)) {
    const Vector3d fs = std::get<model::Box>(fit.shape).size();
    for (int i = 0; i < 3; ++i) {
      int j = 0;
      (Rf.transpose() * Rt.col(i)).cwiseAbs().maxCoeff(&j);
      e.axis_deg = std::max(e.axis_deg, AxisAngleDeg(Rf.col(j), Rt.col(i)));
      e.radius = std::max(e.radius, std::abs(fs[j] / b->size()[i] - 1));
    }
  }
  return e;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Six views per object: 0.6-1.05 m, 30-70 deg elevation, azimuths around the object.
std::vector<ViewSpec> Views(double target_z) {
  const double d[] = {0.6, 0.8, 1.05, 0.7, 0.9, 1.0};
  const double el[] = {30, 50, 70, 45, 60, 35};
  std::vector<ViewSpec> out;
  for (int k = 0; k < 6; ++k) {
    ViewSpec v;
    v.distance = d[k];
    v.elevation = el[k] * kDeg;
    v.azimuth = (17 + 61 * k) * kDeg;
    v.target_W = Vector3d(0, 0, target_z);
    v.seed = static_cast<uint32_t>(100 + k);
    out.push_back(v);
  }
  return out;
}

struct Summary {
  int right = 0, total = 0;
  std::vector<double> centre, axis, radius, height;
  void Add(const Errors& e) {
    ++total;
    if (!e.type_ok) return;
    ++right;
    centre.push_back(e.centre);
    axis.push_back(e.axis_deg);
    radius.push_back(e.radius);
    height.push_back(e.height);
  }
  // `wrong_allowed`: views whose type may be wrong (composites; the issue's >= 95% is for whole
  // evaluations, not six views).
  void Expect(const std::string& what, bool check_height = true, int wrong_allowed = 0,
              double centre_tol = kCentreTol) const {
    std::printf(
        "%-16s type %d/%d  centre %.2f mm  axis %.2f deg  radius/size %.2f%%  height %.2f%%\n",
        what.c_str(), right, total, Median(centre) * 1000, Median(axis), Median(radius) * 100,
        Median(height) * 100);
    EXPECT_GE(right, total - wrong_allowed) << what;
    EXPECT_LE(Median(centre), centre_tol) << what;
    EXPECT_LE(Median(axis), kAxisTolDeg) << what;
    EXPECT_LE(Median(radius), kRadiusTol) << what;
    if (check_height) {
      EXPECT_LE(Median(height), kHeightTol) << what;
    }
  }
};

void PrintHypotheses(const FitResult& r) {
  for (const auto& h : r.hypotheses)
    std::printf("  %s/%s valid=%d in=%.2f rms=%.2fmm score=%.1f %s\n", h.type.c_str(),
                h.source.c_str(), h.valid, h.inlier_fraction, h.rms * 1000, h.score,
                h.why.c_str());
}

// Fits the main primitive of one object over the six views.
Summary FitOverViews(const std::vector<model::Primitive>& shapes_W, double target_z) {
  Summary s;
  for (const ViewSpec& v : Views(target_z)) {
    const SingleView view = RenderSingleView(shapes_W, v);
    const FitResult r = FitPrimitives(view.cloud, view.plane_C);
    if (r.primitives.empty()) {
      ADD_FAILURE() << "nothing fitted: " << r.message;
      s.Add(Errors{});
      continue;
    }
    const Errors e = Compare(r.primitives[0], view.truth_C[0]);
    if (!e.type_ok) {
      ADD_FAILURE() << "view at " << v.distance << " m, " << v.elevation / kDeg << " deg: expected "
                    << model::TypeName(view.truth_C[0].shape) << ", got " << r.message;
      PrintHypotheses(r);
    }
    s.Add(e);
  }
  return s;
}

TEST(FitPrimitivesTest, SphereOnTheTable) {
  FitOverViews({Place(model::Sphere(0.04), {0, 0, 0.04})}, 0.04).Expect("sphere", false);
}

TEST(FitPrimitivesTest, UprightCylinderStandsOnTheTable) {
  FitOverViews({Place(model::Cylinder(0.035, 0.12), {0, 0, 0.06})}, 0.06).Expect("cylinder");
}

TEST(FitPrimitivesTest, LyingCylinder) {
  const Matrix3d R = Yaw(0.4) * Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
  FitOverViews({Place(model::Cylinder(0.03, 0.14), {0, 0, 0.03}, R)}, 0.03)
      .Expect("lying cylinder");
}

TEST(FitPrimitivesTest, UprightConeStandsOnTheTable) {
  FitOverViews({Place(model::Cone(0.045, 0.12), {0, 0, 0.06})}, 0.06).Expect("cone");
}

// A cone on its side as sim::GenerateScene lays it: apex and base rim on the table, one generator
// line on it, the axis rising from the apex at the half-angle; yawed by `yaw`.
model::Primitive LyingCone(double r, double h, double yaw) {
  const double theta = std::atan2(r, h), slant = std::hypot(r, h);
  const Vector3d a = Yaw(yaw) * Vector3d(std::cos(theta), 0, std::sin(theta));  // apex to base
  const Vector3d apex = Yaw(yaw) * Vector3d(-slant / 2, 0, 0);
  return Place(model::Cone(r, h), apex + 0.5 * h * a,
               model::RotationFromZX(-a, Yaw(yaw) * Vector3d::UnitY()));
}

// The half-angle (deg) of the main primitive when it is a cone.
double HalfAngleDeg(const model::Primitive& p) {
  const auto* c = std::get_if<model::Cone>(&p.shape);
  return c ? std::atan2(c->radius(), c->height()) / kDeg : 0;
}

// Thin cones seen from the side are explained almost as well by a cylinder along the generator
// nearest the camera: the half-angle shows in the points near the apex, whose normals (from a
// 15 mm neighbourhood that wraps around the tip) are unreliable. They must still come out as
// cones with the right half-angle.
TEST(FitPrimitivesTest, ThinLyingConesAreConesWithTheirHalfAngle) {
  struct Case {
    double r, h, yaw;
  };
  // Seen from its base (the first view of the first case), a cone's side is foreshortened and
  // the flat base dominates: end_cone. In the third case's second view, from its base too, the
  // table band cuts the base's lowest part, so end_cone's centre and radius come out short;
  // lying_end_cone, the base tilted by the half-angle with its rim on the table, is the cone.
  for (const Case& c :
       {Case{0.022, 0.135, 0.3}, Case{0.034, 0.174, -0.5}, Case{0.03, 0.09, 1.2}}) {
    const model::Primitive truth = LyingCone(c.r, c.h, c.yaw);
    const double true_deg = std::atan2(c.r, c.h) / kDeg;
    Summary s;
    std::vector<double> angle_error;
    for (const ViewSpec& v : Views(c.r)) {
      const SingleView view = RenderSingleView({truth}, v);
      const FitResult r = FitPrimitives(view.cloud, view.plane_C);
      ASSERT_FALSE(r.primitives.empty()) << r.message;
      const Errors e = Compare(r.primitives[0], view.truth_C[0]);
      if (!e.type_ok) {
        std::printf("cone r %.3f h %.3f, view at %.2f m, %.0f deg: %s\n", c.r, c.h, v.distance,
                    v.elevation / kDeg, r.message.c_str());
        PrintHypotheses(r);
      }
      if (e.type_ok) angle_error.push_back(std::abs(HalfAngleDeg(r.primitives[0]) - true_deg));
      s.Add(e);
    }
    char what[64];
    std::snprintf(what, sizeof what, "lying cone %.0f deg", true_deg);
    s.Expect(what);
    std::printf("  half-angle %.1f deg, median error %.2f deg\n", true_deg, Median(angle_error));
    EXPECT_LE(Median(angle_error), 1.0) << what;
  }
}

// A wide cone lying on its side, seen from its base less than its half-angle off its axis: its
// side faces away from the camera, and the cloud is the base alone, a flat disc tilted by the
// half-angle from the vertical (which a thin box explained better: the points behind its front
// face counted on its back face). A box resting on the table stands on a face; the cone lying on
// its side has its base tilted so and its rim on the table, which gives the half-angle and the
// apex.
TEST(FitPrimitivesTest, WideLyingConeSeenFromItsBaseIsACone) {
  struct Case {
    double r, h, yaw;
  };
  struct Offset {
    double distance, elevation_deg, azimuth_deg;  // elevation above the axis's, azimuth from it
  };
  const Offset offsets[] = {{0.7, 6, 0}, {0.85, 12, 8}, {1.0, 18, -6}, {0.9, 10, -12}};
  for (const Case& c : {Case{0.036, 0.060, 0.4}, Case{0.045, 0.060, -1.0},
                        Case{0.035, 0.070, 2.2}}) {
    const model::Primitive truth = LyingCone(c.r, c.h, c.yaw);
    const double theta = std::atan2(c.r, c.h);
    const Vector3d axis_W = -truth.X_WP.linear().col(2);  // apex to base: the base's normal
    Summary s;
    std::vector<double> angle_error;
    for (size_t k = 0; k < std::size(offsets); ++k) {
      ViewSpec v;
      v.distance = offsets[k].distance;
      v.elevation = theta + offsets[k].elevation_deg * kDeg;
      v.azimuth = c.yaw + offsets[k].azimuth_deg * kDeg;
      v.target_W = truth.X_WP.translation();
      v.seed = static_cast<uint32_t>(200 + k);
      const Vector3d to_camera(std::cos(v.elevation) * std::cos(v.azimuth),
                               std::cos(v.elevation) * std::sin(v.azimuth), std::sin(v.elevation));
      // The side is hidden: the view is less than the half-angle off the axis.
      ASSERT_LT(std::acos(to_camera.dot(axis_W)), theta - 3 * kDeg);
      const SingleView view = RenderSingleView({truth}, v);
      const FitResult r = FitPrimitives(view.cloud, view.plane_C);
      ASSERT_FALSE(r.primitives.empty()) << r.message;
      const Errors e = Compare(r.primitives[0], view.truth_C[0]);
      if (!e.type_ok) {
        ADD_FAILURE() << "cone r " << c.r << " h " << c.h << ", view " << k << ": " << r.message;
        PrintHypotheses(r);
      }
      if (e.type_ok) angle_error.push_back(std::abs(HalfAngleDeg(r.primitives[0]) - theta / kDeg));
      s.Add(e);
    }
    char what[64];
    std::snprintf(what, sizeof what, "base-on cone %.0f deg", theta / kDeg);
    s.Expect(what);
    std::printf("  half-angle %.1f deg, median error %.2f deg\n", theta / kDeg,
                Median(angle_error));
    EXPECT_LE(Median(angle_error), 1.0) << what;
  }
}

// A box leaning 20 degrees about a horizontal axis, one edge on the table (against something
// out of sight): no face on the support, but it explains clearly more points than any other
// shape, so it stays a box.
TEST(FitPrimitivesTest, LeaningBoxThatExplainsMoreIsStillABox) {
  const Matrix3d R = Yaw(0.5) * Eigen::AngleAxisd(20 * kDeg, Vector3d::UnitY()).toRotationMatrix();
  const Vector3d half(0.06, 0.04, 0.025);
  double bottom = 0;  // the lowest corner's height below the centre
  for (double sx : {-1.0, 1.0})
    for (double sz : {-1.0, 1.0})
      bottom = std::max(bottom, -(R * Vector3d(sx * half.x(), 0, sz * half.z())).z());
  const model::Primitive truth = Place(model::Box(0.12, 0.08, 0.05), {0, 0, bottom}, R);
  Summary s;
  for (const ViewSpec& v : Views(bottom)) {
    const SingleView view = RenderSingleView({truth}, v);
    const FitResult r = FitPrimitives(view.cloud, view.plane_C);
    ASSERT_FALSE(r.primitives.empty()) << r.message;
    const Errors e = Compare(r.primitives[0], view.truth_C[0]);
    s.Add(e);
    if (!e.type_ok) {
      ADD_FAILURE() << "view at " << v.distance << " m: " << r.message;
      PrintHypotheses(r);
      continue;
    }
    // It won as a box off the support, by the points it explains.
    bool reason = false;
    for (const auto& h : r.hypotheses)
      reason |= h.why.find("no face on the support") != std::string::npos &&
                h.why.find("best score") == 0;
    EXPECT_TRUE(reason) << r.message;
  }
  s.Expect("leaning box", false);
}

TEST(FitPrimitivesTest, ThinUprightConeIsACone) {
  // 10.4 deg: within 15 mm of the apex its cross-section is under 3 mm across.
  const model::Primitive truth = Place(model::Cone(0.0235, 0.1287), {0, 0, 0.1287 / 2});
  FitOverViews({truth}, 0.06).Expect("thin cone");
}

TEST(FitPrimitivesTest, BoxOnAFaceTurnedAboutTheVertical) {
  FitOverViews({Place(model::Box(0.06, 0.10, 0.16), {0, 0, 0.08}, Yaw(0.3))}, 0.08)
      .Expect("box", false);
  FitOverViews({Place(model::Box(0.14, 0.08, 0.05), {0, 0, 0.025}, Yaw(-0.7))}, 0.025)
      .Expect("flat box", false);
}

TEST(FitPrimitivesTest, BoxHiddenSidesAreNotDeeperThanTheVisibleFaces) {
  // Mixed-depth pixels past the silhouette lie behind the box; they must not push its hidden
  // faces out: in every view no side is more than 5% too long.
  const model::Primitive truth = Place(model::Box(0.06, 0.10, 0.16), {0, 0, 0.08}, Yaw(0.3));
  for (const ViewSpec& v : Views(0.08)) {
    const SingleView view = RenderSingleView({truth}, v);
    const FitResult r = FitPrimitives(view.cloud, view.plane_C);
    ASSERT_FALSE(r.primitives.empty()) << r.message;
    const auto* box = std::get_if<model::Box>(&r.primitives[0].shape);
    ASSERT_NE(box, nullptr) << r.message;
    const Matrix3d Rf = r.primitives[0].X_WP.linear(), Rt = view.truth_C[0].X_WP.linear();
    const Vector3d true_size = std::get<model::Box>(view.truth_C[0].shape).size();
    for (int i = 0; i < 3; ++i) {
      int j = 0;
      (Rf.transpose() * Rt.col(i)).cwiseAbs().maxCoeff(&j);
      EXPECT_LE(box->size()[j], 1.05 * true_size[i])
          << "side " << i << ", view at " << v.distance << " m, " << v.elevation / kDeg << " deg";
    }
  }
}

TEST(FitPrimitivesTest, MugIsACylinderAndAHandle) {
  const std::vector<model::Primitive> mug = {
      Place(model::Cylinder(0.04, 0.095), {0, 0, 0.0475}),
      Place(model::Box(0.03, 0.012, 0.06), {0.052, 0, 0.05})};
  constexpr double kHandleTol = 0.025;  // a box, or a cone over two of its faces
  Summary body;
  for (ViewSpec v : Views(0.05)) {
    v.azimuth = std::fmod(v.azimuth, M_PI / 2) - M_PI / 4 + M_PI / 2;  // the handle in sight
    const SingleView view = RenderSingleView(mug, v);
    const FitResult r = FitPrimitives(view.cloud, view.plane_C);
    ASSERT_GE(r.primitives.size(), 2u) << r.message;
    body.Add(Compare(r.primitives[0], view.truth_C[0]));
    // The handle: a further primitive near it.
    double best = 1;
    size_t handle = 0;
    for (size_t k = 1; k < r.primitives.size(); ++k) {
      const double d =
          (r.primitives[k].X_WP.translation() - view.truth_C[1].X_WP.translation()).norm();
      if (d < best) best = d, handle = k;
    }
    EXPECT_LE(best, kHandleTol) << r.message;
    // As a box it is neither stood on the table (its bottom is 2 cm up: it would be 40% too tall)
    // nor cut short where it meets the body (the body explains the points within 1.5
    // thresholds of it: 25% too short).
    if (handle > 0 && std::holds_alternative<model::Box>(r.primitives[handle].shape)) {
      const Errors e = Compare(r.primitives[handle], view.truth_C[1]);
      std::printf("  handle box: centre %.1f mm, worst side %.0f%%\n", e.centre * 1000,
                  e.radius * 100);
      EXPECT_LE(e.radius, 0.2) << r.message;
    }
  }
  body.Expect("mug body");
}

TEST(FitPrimitivesTest, FlaskIsAConeAndANeck) {
  const std::vector<model::Primitive> flask = {
      Place(model::Cone(0.051, 0.175), {0, 0, 0.0875}),
      Place(model::Cylinder(0.018, 0.055), {0, 0, 0.1525})};
  Summary body, neck;
  for (const ViewSpec& v : Views(0.09)) {
    const SingleView view = RenderSingleView(flask, v);
    const FitResult r = FitPrimitives(view.cloud, view.plane_C);
    ASSERT_GE(r.primitives.size(), 2u) << r.message;
    body.Add(Compare(r.primitives[0], view.truth_C[0]));
    neck.Add(Compare(r.primitives[1], view.truth_C[1]));
  }
  body.Expect("flask body");
  // The neck's lower part is within 1.5 thresholds of the cone (whose apex lies inside it), so
  // the body explains it and the neck is fitted to its upper part; its end is then moved down
  // over the points outside the cone that lie on it.
  neck.Expect("flask neck");
}

TEST(FitPrimitivesTest, SameInputSameOutputOnAnyThreadCount) {
  ViewSpec v;
  // A flask: two parts, and cones seeded from the best cylinder after the other hypotheses.
  const SingleView view = RenderSingleView({Place(model::Cone(0.051, 0.175), {0, 0, 0.0875}),
                                            Place(model::Cylinder(0.018, 0.055), {0, 0, 0.1525})},
                                           v);
  const FitResult a = FitPrimitives(view.cloud, view.plane_C);
  for (int threads : {1, 3}) {
    FitOptions o;
    o.threads = threads;
    const FitResult b = FitPrimitives(view.cloud, view.plane_C, o);
    ASSERT_EQ(a.primitives.size(), b.primitives.size());
    for (size_t k = 0; k < a.primitives.size(); ++k)
      EXPECT_EQ(model::ToString(a.primitives[k]), model::ToString(b.primitives[k]));
    EXPECT_EQ(a.primitive_inliers, b.primitive_inliers);
    EXPECT_EQ(a.leftover, b.leftover);
    EXPECT_EQ(a.message, b.message);
    ASSERT_EQ(a.hypotheses.size(), b.hypotheses.size());
    for (size_t k = 0; k < a.hypotheses.size(); ++k) {
      EXPECT_EQ(a.hypotheses[k].source, b.hypotheses[k].source);
      EXPECT_EQ(a.hypotheses[k].score, b.hypotheses[k].score) << k;  // bit for bit
      EXPECT_EQ(a.hypotheses[k].why, b.hypotheses[k].why);
    }
  }
  EXPECT_GE(a.primitives.size(), 2u) << a.message;
  int from_cylinder = 0;
  for (const auto& h : a.hypotheses) from_cylinder += h.source == "cylinder_cone";
  EXPECT_GT(from_cylinder, 0);
}

TEST(FitPrimitivesTest, EveryHypothesisIsReportedWithAReason) {
  const SingleView view = RenderSingleView({Place(model::Sphere(0.04), {0, 0, 0.04})}, ViewSpec{});
  const FitResult r = FitPrimitives(view.cloud, view.plane_C);
  ASSERT_FALSE(r.primitives.empty()) << r.message;
  int winners = 0;
  bool types[4] = {false, false, false, false};
  for (const auto& h : r.hypotheses) {
    EXPECT_FALSE(h.why.empty());
    winners += h.why == "best score";
    for (int t = 0; t < 4; ++t)
      types[t] |= h.type == std::string(t == 0   ? "sphere"
                                        : t == 1 ? "cylinder"
                                        : t == 2 ? "cone"
                                                 : "box");
  }
  EXPECT_EQ(winners, 1);
  for (bool t : types) EXPECT_TRUE(t);
}

// Rows of a sparse scan cut off a large flat face: one row (a line), or a few parallel rows (a
// strip a few centimetres wide), in front of the sensor, their normals facing it.
PointCloud ScanRows(int rows, double row_gap) {
  PointCloud c;
  uint32_t state = 12345;
  auto jitter = [&state] {  // +-1 mm, a fixed sequence
    state = state * 1664525u + 1013904223u;
    return 0.002 * (static_cast<double>(state >> 8) / 16777216.0 - 0.5);
  };
  for (int r = 0; r < rows; ++r) {
    for (int i = 0; i < 50; ++i) {
      c.points.emplace_back(static_cast<float>(-0.1 + 0.004 * i), static_cast<float>(r * row_gap),
                            static_cast<float>(1.0 + jitter()));
      c.normals.emplace_back(0.f, 0.f, -1.f);
    }
  }
  return c;
}

TEST(FitPrimitivesTest, AScanRowIsNoShape) {
  const FitResult r = FitPrimitives(ScanRows(1, 0), std::nullopt);
  EXPECT_TRUE(r.primitives.empty());
  EXPECT_EQ(r.leftover.size(), 50u);
  EXPECT_NE(r.message.find("along a line"), std::string::npos) << r.message;
}

// Two or three rows 12 mm apart fit a cylinder of any large radius through them, or a strip; the
// fit gives no cylinder (it must bow by more than the noise) and, on a support 28 cm below (the
// rows on a large box's front), no box thinner than 4 mm either.
TEST(FitPrimitivesTest, AFewScanRowsOnAFaceAreNoCylinderAndNoSheet) {
  const Eigen::Vector4d support(0, -1, 0, 0.3);  // y = 0.3 m, up -y as in the optical frame
  for (int rows : {2, 3}) {
    for (const auto& plane : {std::optional<Eigen::Vector4d>(), std::optional(support)}) {
      SCOPED_TRACE(std::to_string(rows) + (plane ? " rows on a support" : " rows"));
      const FitResult r = FitPrimitives(ScanRows(rows, 0.012), plane);
      for (const auto& p : r.primitives) {
        EXPECT_FALSE(std::holds_alternative<model::Cylinder>(p.shape)) << r.message;
        const auto* b = std::get_if<model::Box>(&p.shape);
        if (b && plane) {
          EXPECT_GE(b->size().minCoeff(), FitOptions{}.min_radius) << r.message;
        }
      }
    }
  }
}

TEST(FitPrimitivesTest, TooFewPointsOrBadInputAreHandled) {
  PointCloud few;
  for (int i = 0; i < 5; ++i) {
    few.points.emplace_back(0.01f * i, 0.f, 1.f);
    few.normals.emplace_back(0.f, 0.f, -1.f);
  }
  const FitResult r = FitPrimitives(few, std::nullopt);
  EXPECT_TRUE(r.primitives.empty());
  EXPECT_EQ(r.leftover.size(), 5u);
  EXPECT_NE(r.message.find("too few"), std::string::npos) << r.message;
  EXPECT_TRUE(FitPrimitives(PointCloud{}, std::nullopt).primitives.empty());

  PointCloud no_normals = few;
  no_normals.normals.clear();
  EXPECT_THROW_MESSAGE(FitPrimitives(no_normals, std::nullopt), "normal");
  EXPECT_THROW_MESSAGE(FitPrimitives(few, Eigen::Vector4d(0, 2, 0, 1)), "support_plane");

  FitOptions bad;
  bad.distance_threshold = -1;
  EXPECT_THROW_MESSAGE(FitPrimitives(few, std::nullopt, bad), "distance_threshold");
  FitOptions cone;
  cone.max_cone_half_angle = 0.01;
  std::string error;
  EXPECT_FALSE(cone.IsValid(&error));
  EXPECT_NE(error.find("max_cone_half_angle"), std::string::npos) << error;
  FitOptions normals;
  normals.normal_radius = -0.01;
  EXPECT_THROW_MESSAGE(FitPrimitives(few, std::nullopt, normals), "normal_radius");
  normals.normal_radius = 0;
  normals.normal_k = -1;
  EXPECT_THROW_MESSAGE(FitPrimitives(few, std::nullopt, normals), "normal_k");
  normals.normal_k = 0;  // both 0: the model's normal at the point
  EXPECT_TRUE(normals.IsValid(nullptr));
  FitOptions threads;
  threads.threads = 0;
  EXPECT_THROW_MESSAGE(FitPrimitives(few, std::nullopt, threads), "threads");
  EXPECT_TRUE(FitOptions{}.IsValid(nullptr));
}

}  // namespace
}  // namespace perception
