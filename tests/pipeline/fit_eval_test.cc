// The evaluation's matching and metrics (pipeline/fit_eval.h) on hand-made true and fitted scenes
// with known errors.

#include "pipeline/fit_eval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "model/scene.h"
#include "tests/common/test_util.h"

namespace {

constexpr double kDeg = M_PI / 180.0;

model::Primitive Prim(const std::string& name, const model::Shape& shape, const Eigen::Vector3d& p,
                      const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  model::Primitive prim{name, shape, Eigen::Isometry3d::Identity(), std::nullopt, std::nullopt};
  prim.X_WP.linear() = R;
  prim.X_WP.translation() = p;
  return prim;
}

model::SceneObject Object(const std::string& name, std::vector<model::Primitive> prims) {
  model::SceneObject o;
  o.name = name;
  o.primitives = std::move(prims);
  return o;
}

Eigen::Matrix3d Rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// A true scene: a cylinder, a box and a mug (cylinder body + box handle), well apart.
model::Scene TrueScene() {
  model::Scene s;
  s.frame = "sensor";
  const Eigen::Matrix3d R = Rot(0.3, {1, 2, 3});
  s.objects.push_back(Object("can", {Prim("body", model::Cylinder(0.03, 0.1), {0, 0, 0.8}, R)}));
  s.objects.push_back(Object("box", {Prim("box", model::Box(0.04, 0.08, 0.12), {0.2, 0, 0.8}, R)}));
  s.objects.push_back(
      Object("mug", {Prim("body", model::Cylinder(0.04, 0.1), {-0.2, 0, 0.8}),
                     Prim("handle", model::Box(0.0375, 0.016, 0.06), {-0.14, 0, 0.8})}));
  return s;
}

TEST(FitEvalTest, ShiftedAndTiltedCylinderGivesItsCentreAndAxisErrors) {
  const model::Primitive truth = TrueScene().objects[0].primitives[0];
  const Eigen::Vector3d shift = Eigen::Vector3d(1, -2, 2).normalized() * 0.003;
  // Tilted 2 deg about an axis perpendicular to the cylinder's.
  const Eigen::Vector3d tilt_axis = truth.X_WP.rotation().col(0);
  model::Primitive fitted =
      Prim("c", model::Cylinder(0.0315, 0.09), truth.X_WP.translation() + shift,
           Rot(2 * kDeg, tilt_axis) * truth.X_WP.rotation());
  EXPECT_NEAR(pipeline::CenterError(truth, fitted), 0.003, 1e-12);
  EXPECT_NEAR(pipeline::AxisError(truth, fitted), 2 * kDeg, 1e-9);
  EXPECT_NEAR(pipeline::SizeError(truth, fitted), 0.05, 1e-12);
  EXPECT_NEAR(pipeline::HeightError(truth, fitted), 0.1, 1e-12);
  // A cylinder's axis has no sign: flipped, the error is still 2 deg.
  fitted.X_WP.linear() = fitted.X_WP.rotation() * Rot(M_PI, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(pipeline::AxisError(truth, fitted), 2 * kDeg, 1e-9);
}

TEST(FitEvalTest, ConeAxisHasASign) {
  const model::Primitive truth =
      Prim("body", model::Cone(0.04, 0.1), {0, 0, 1}, Rot(0.4, {0, 1, 1}));
  model::Primitive fitted = truth;
  fitted.X_WP.linear() = truth.X_WP.rotation() * Rot(M_PI - 3 * kDeg, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(pipeline::AxisError(truth, fitted), (180 - 3) * kDeg, 1e-9);
}

TEST(FitEvalTest, BoxRotatedAboutItsAxisWithSwappedSizesIsTheSameBox) {
  const model::Primitive truth = TrueScene().objects[1].primitives[0];
  const model::Primitive fitted =
      Prim("b", model::Box(0.08, 0.04, 0.12), truth.X_WP.translation(),
           truth.X_WP.rotation() * Rot(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(pipeline::AxisError(truth, fitted), 0.0, 1e-9);
  EXPECT_NEAR(pipeline::SizeError(truth, fitted), 0.0, 1e-12);
  EXPECT_NEAR(pipeline::CenterError(truth, fitted), 0.0, 1e-12);
  // The same box turned upside down (about x), and any axis order: still 0.
  const model::Primitive flipped =
      Prim("b", model::Box(0.12, 0.08, 0.04), truth.X_WP.translation(),
           truth.X_WP.rotation() * Rot(M_PI, Eigen::Vector3d::UnitX()) *
               Rot(M_PI / 2, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(pipeline::AxisError(truth, flipped), 0.0, 1e-9);
  EXPECT_NEAR(pipeline::SizeError(truth, flipped), 0.0, 1e-12);
}

TEST(FitEvalTest, BoxTurnedFiveDegreesWithOneSideTenPercentLong) {
  const model::Primitive truth = TrueScene().objects[1].primitives[0];
  // Described along other axes (x and y swapped), then turned 5 deg about the true z.
  const model::Primitive fitted =
      Prim("b", model::Box(0.088, 0.04, 0.12), truth.X_WP.translation(),
           truth.X_WP.rotation() * Rot(5 * kDeg, Eigen::Vector3d::UnitZ()) *
               Rot(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(pipeline::AxisError(truth, fitted), 5 * kDeg, 1e-9);
  EXPECT_NEAR(pipeline::SizeError(truth, fitted), 0.1, 1e-12);  // 0.088 against the true 0.08
}

TEST(FitEvalTest, MeasuresNeedTheSameType) {
  const model::Primitive cyl = TrueScene().objects[0].primitives[0];
  const model::Primitive cone = Prim("c", model::Cone(0.03, 0.1), cyl.X_WP.translation());
  EXPECT_TRUE(std::isnan(pipeline::AxisError(cyl, cone)));
  EXPECT_TRUE(std::isnan(pipeline::SizeError(cyl, cone)));
  EXPECT_TRUE(std::isnan(pipeline::HeightError(cyl, cone)));
  const model::Primitive sphere = Prim("s", model::Sphere(0.03), {0, 0, 0});
  EXPECT_TRUE(std::isnan(pipeline::AxisError(sphere, sphere)));
  EXPECT_TRUE(std::isnan(pipeline::HeightError(sphere, sphere)));
  EXPECT_NEAR(pipeline::SizeError(sphere, Prim("s", model::Sphere(0.033), {0, 0, 0})), 0.1, 1e-12);
}

TEST(FitEvalTest, PerfectFitMatchesEverythingWithZeroErrors) {
  const model::Scene truth = TrueScene();
  model::Scene fitted = truth;
  std::reverse(fitted.objects.begin(), fitted.objects.end());  // order does not matter
  const pipeline::SceneEvaluation e = pipeline::EvaluateFit(truth, fitted);
  ASSERT_EQ(e.object_matches.size(), 3u);
  ASSERT_EQ(e.truth.size(), 4u);
  for (const auto& t : e.truth) {
    EXPECT_TRUE(t.found) << t.object << "/" << t.primitive;
    EXPECT_EQ(t.fitted_object, t.object);
    EXPECT_EQ(t.fitted_primitive, t.primitive);
    EXPECT_NEAR(t.center_error, 0, 1e-12);
    EXPECT_NEAR(t.size_error, 0, 1e-12);
  }
  const pipeline::EvalSummary s = pipeline::Summarize({e});
  ASSERT_EQ(s.types.size(), 4u);
  const pipeline::TypeSummary& cyl = s.types[1];
  EXPECT_EQ(cyl.type, "cylinder");
  EXPECT_EQ(cyl.true_count, 2);
  EXPECT_DOUBLE_EQ(cyl.Recall(), 1.0);
  EXPECT_DOUBLE_EQ(cyl.Precision(), 1.0);
  EXPECT_DOUBLE_EQ(cyl.TypeAccuracy(), 1.0);
  EXPECT_EQ(s.types[3].true_count, 2);  // the box and the mug's handle
  EXPECT_TRUE(s.targets[1].Holds());
  EXPECT_TRUE(s.targets[3].Holds());
  EXPECT_FALSE(s.targets[0].has_data);  // no sphere
  EXPECT_FALSE(s.targets[0].Holds());
}

TEST(FitEvalTest, MissingObjectLowersRecallAndExtraOneLowersPrecision) {
  const model::Scene truth = TrueScene();
  model::Scene fitted = truth;
  fitted.objects.erase(fitted.objects.begin() + 1);  // the box is missed
  fitted.objects.push_back(  // and a sphere is fitted where there is nothing
      Object("ghost", {Prim("sphere", model::Sphere(0.03), {0, 0.3, 0.9})}));
  const pipeline::SceneEvaluation e = pipeline::EvaluateFit(truth, fitted);
  EXPECT_EQ(e.object_matches.size(), 2u);
  const pipeline::EvalSummary s = pipeline::Summarize({e});
  EXPECT_EQ(s.objects.true_count, 3);
  EXPECT_EQ(s.objects.found, 2);
  EXPECT_EQ(s.objects.fitted_count, 3);
  EXPECT_EQ(s.objects.fitted_matched, 2);
  EXPECT_NEAR(s.objects.Recall(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.objects.Precision(), 2.0 / 3.0, 1e-12);
  const pipeline::TypeSummary& box = s.types[3];
  EXPECT_EQ(box.true_count, 2);
  EXPECT_EQ(box.found, 1);  // only the handle
  EXPECT_DOUBLE_EQ(box.Recall(), 0.5);
  const pipeline::TypeSummary& sphere = s.types[0];
  EXPECT_EQ(sphere.true_count, 0);
  EXPECT_EQ(sphere.fitted_count, 1);
  EXPECT_DOUBLE_EQ(sphere.Precision(), 0.0);
  EXPECT_TRUE(std::isnan(sphere.Recall()));
}

TEST(FitEvalTest, WrongTypeLowersTypeAccuracyAndMissingHandleLowersBoxRecall) {
  const model::Scene truth = TrueScene();
  model::Scene fitted = truth;
  // The can fitted as a cone 2 mm off; the mug without its handle.
  fitted.objects[0].primitives[0] = Prim("body", model::Cone(0.03, 0.1), {0.002, 0, 0.8},
                                         truth.objects[0].primitives[0].X_WP.rotation());
  fitted.objects[2].primitives.pop_back();
  const pipeline::SceneEvaluation e = pipeline::EvaluateFit(truth, fitted);
  ASSERT_EQ(e.truth.size(), 4u);
  EXPECT_TRUE(e.truth[0].found);
  EXPECT_EQ(e.truth[0].fitted_type, "cone");
  EXPECT_NEAR(e.truth[0].center_error, 0.002, 1e-12);
  EXPECT_TRUE(std::isnan(e.truth[0].axis_error));
  EXPECT_TRUE(e.truth[3].object_found);
  EXPECT_FALSE(e.truth[3].found);  // the handle
  const pipeline::EvalSummary s = pipeline::Summarize({e});
  EXPECT_DOUBLE_EQ(s.types[1].TypeAccuracy(), 0.5);  // the mug body right, the can wrong
  EXPECT_FALSE(s.targets[1].type_ok);
  EXPECT_DOUBLE_EQ(s.types[3].Recall(), 0.5);
  EXPECT_DOUBLE_EQ(s.types[2].Precision(), 1.0);  // the cone matched the can
}

TEST(FitEvalTest, ObjectsFartherThanTheLimitDoNotMatchAndMatchingIsOneToOne) {
  const model::Scene truth = TrueScene();
  model::Scene fitted;
  // Two fitted copies of the can, 1 cm and 3 cm off, and one 6 cm off (beyond 5 cm).
  for (double dx : {0.03, 0.01, 0.06}) {
    model::SceneObject o = truth.objects[0];
    o.primitives[0].X_WP.translation().y() += dx;
    o.name = "fit" + std::to_string(fitted.objects.size());
    fitted.objects.push_back(o);
  }
  const pipeline::SceneEvaluation e = pipeline::EvaluateFit(truth, fitted);
  ASSERT_EQ(e.object_matches.size(), 1u);
  EXPECT_EQ(e.object_matches[0], std::make_pair(0, 1));  // the nearest
  EXPECT_NEAR(e.truth[0].center_error, 0.01, 1e-12);
  int matched = 0;
  for (const auto& f : e.fitted) matched += f.matched;
  EXPECT_EQ(matched, 1);
}

TEST(FitEvalTest, KindsCountObjectsFoundAndMainTypes) {
  const model::Scene truth = TrueScene();
  model::Scene fitted = truth;
  fitted.objects[0].primitives[0] = Prim("body", model::Cone(0.03, 0.1), {0.002, 0, 0.8});
  fitted.objects.erase(fitted.objects.begin() + 1);  // the box is missed
  const pipeline::SceneEvaluation e = pipeline::EvaluateFit(truth, fitted);
  const std::vector<pipeline::KindSummary> kinds =
      pipeline::SummarizeKinds({e, pipeline::EvaluateFit(truth, truth)},
                               {{"cylinder", "box", "mug"}, {"cylinder", "box", "mug"}});
  ASSERT_EQ(kinds.size(), 3u);
  EXPECT_EQ(kinds[0].kind, "box");  // alphabetical
  EXPECT_EQ(kinds[0].objects, 2);
  EXPECT_EQ(kinds[0].found, 1);
  EXPECT_EQ(kinds[1].kind, "cylinder");
  EXPECT_EQ(kinds[1].found, 2);
  EXPECT_EQ(kinds[1].main_type_correct, 1);
  EXPECT_NEAR(kinds[1].center_mm.median, 1.0, 1e-9);  // 2 mm and 0 mm
  EXPECT_EQ(kinds[2].main_type_correct, 2);
  EXPECT_NE(pipeline::FormatKinds(kinds).find("cylinder"), std::string::npos);
  EXPECT_THROW_MESSAGE(pipeline::SummarizeKinds({e}, {{"cylinder"}}), "more objects");
  EXPECT_THROW_MESSAGE(pipeline::SummarizeKinds({e}, {}), "0 kind lists for 1 scenes");
}

TEST(FitEvalTest, QuantilesInterpolateAndIgnoreNaN) {
  const pipeline::Quantiles q = pipeline::ComputeQuantiles({5, 1, NAN, 3, 2, 4});
  EXPECT_EQ(q.count, 5);
  EXPECT_DOUBLE_EQ(q.median, 3.0);
  EXPECT_DOUBLE_EQ(q.p90, 4.6);
  EXPECT_EQ(pipeline::ComputeQuantiles({}).count, 0);
  EXPECT_TRUE(std::isnan(pipeline::ComputeQuantiles({NAN}).median));
}

TEST(FitEvalTest, TableShowsEveryTypeAndTheTargets) {
  const std::string table = pipeline::FormatSummary(
      pipeline::Summarize({pipeline::EvaluateFit(TrueScene(), TrueScene())}));
  for (const char* word : {"sphere", "cylinder", "cone", "box", "objects", "targets"})
    EXPECT_NE(table.find(word), std::string::npos) << word << "\n" << table;
  EXPECT_NE(table.find("cylinder holds"), std::string::npos) << table;
  EXPECT_NE(table.find("sphere   no matched primitives"), std::string::npos) << table;
}

TEST(FitEvalTest, InvalidOptionsNameTheField) {
  pipeline::MatchOptions o;
  o.max_object_distance = -1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("max_object_distance"), std::string::npos) << error;
  EXPECT_THROW_MESSAGE(pipeline::EvaluateFit(TrueScene(), TrueScene(), o),
                       "max_object_distance.*-1");
}

}  // namespace
