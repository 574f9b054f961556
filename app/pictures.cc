#include "app/pictures.h"

#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "arm/arm_model.h"
#include "planning/arm_reach.h"
#include "viz/camera.h"
#include "viz/canvas.h"
#include "viz/image.h"

namespace app {
namespace {

constexpr int kWidth = 800, kHeight = 600;

viz::Color RuleColor(const std::string& rule) {
  static const std::map<std::string, viz::Color> colors = {{"box", {214, 96, 77}},
                                                           {"sphere", {90, 160, 70}},
                                                           {"cylinder_side", {52, 101, 164}},
                                                           {"cylinder_end", {150, 90, 180}},
                                                           {"cone_side", {32, 150, 160}},
                                                           {"cone_end", {200, 140, 20}},
                                                           {"cone_rim", {180, 60, 140}}};
  const auto it = colors.find(rule);
  return it == colors.end() ? viz::Color{90, 90, 90} : it->second;
}

// A view from above and to the side of the scene, with the world's +z up.
Eigen::Vector3d ObliqueView() { return Eigen::Vector3d(-0.55, -0.75, -0.45).normalized(); }

Eigen::Vector3d UpFor(const Eigen::Vector3d& view) {
  return std::abs(view.normalized().z()) > 0.95 ? Eigen::Vector3d::UnitX()
                                                : Eigen::Vector3d::UnitZ();
}

std::string Fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

viz::Image CandidatesPicture(const model::SceneObject& object, const planning::ObjectPlan& plan) {
  const model::TriangleMesh prims = model::PrimitivesMesh(object);
  Eigen::AlignedBox3d bounds = prims.Bounds();
  for (const auto& c : plan.candidates) bounds.extend(c.X_WH_start.translation());
  const viz::Camera camera =
      viz::Camera::Fit(bounds, ObliqueView(), UpFor(ObliqueView()), kWidth, kHeight);
  viz::Canvas canvas(camera);
  canvas.DrawMesh(prims, viz::Color{205, 205, 200}, 0.85);
  const double scale = std::max(0.02, 0.12 * bounds.sizes().norm());
  std::map<std::string, int> counts;
  for (const auto& c : plan.candidates) {
    const viz::Color color = RuleColor(c.rule);
    const Eigen::Vector3d p = c.X_WH_start.translation();
    canvas.DrawBall(p, 0.06 * scale, color);
    canvas.DrawArrow(p, p + 0.9 * scale * c.X_WH_start.linear().col(2), color, 2);
    canvas.DrawArrow(p, p + 0.4 * scale * c.X_WH_start.linear().col(0), viz::Color{40, 40, 40}, 2);
    ++counts[c.rule];
  }
  canvas.DrawText(object.name + ": " + std::to_string(plan.candidates.size()) +
                      " grasp starts (ball: palm centre, long arrow: approach, dark arrow: thumb)",
                  10, 10, 0.55);
  int y = 36;
  for (const auto& [rule, n] : counts) {
    canvas.DrawText(rule + ": " + std::to_string(n), 10, y, 0.55, RuleColor(rule));
    y += 22;
  }
  return canvas.Finish();
}

viz::Image GraspPanel(const planning::GraspScene& scene, const planning::GraspResult& g,
                      const hand::HandModel& hand, int rank) {
  const model::TriangleMesh hand_W = hand::PosedHandMesh(hand, g.closed).Transformed(g.X_WH);
  Eigen::AlignedBox3d bounds = scene.object_W.Bounds();
  bounds.extend(hand_W.Bounds());
  // Look across the grasp: along the palm's y axis (perpendicular to approach and thumb), from
  // a little above, so the fingers are seen closing on the object.
  Eigen::Vector3d view = g.X_WH.linear().col(1) - 0.35 * Eigen::Vector3d::UnitZ();
  view.normalize();
  const viz::Camera camera = viz::Camera::Fit(bounds, view, UpFor(view), kWidth / 2, kHeight / 2);
  viz::Canvas canvas(camera);
  canvas.DrawMesh(scene.object_W, viz::Color{120, 170, 215});
  for (const auto& o : scene.obstacles_W) canvas.DrawMesh(o, viz::Color{170, 160, 150});
  canvas.DrawMesh(hand_W);
  // The arm holding the hand, when the grasp was planned with one.
  if (const auto* arm = dynamic_cast<const planning::ArmReachChecker*>(scene.arm.get())) {
    if (g.arm_joints.size() == 6) {
      canvas.DrawMesh(arm::PosedArmMesh(arm->reach().arm(), arm::JointVector(g.arm_joints))
                          .Transformed(arm->reach().X_WB()),
                      viz::Color{235, 140, 40});
    }
  }
  for (const auto& c : g.contacts) canvas.DrawBall(c.contact.p_W, 0.004, viz::Color{220, 30, 30});
  canvas.DrawText("#" + std::to_string(rank) + "  eps " + Fixed(g.quality.epsilon, 3) + "  " +
                      g.candidate.rule + (g.quality.force_closure ? "" : "  (no F-C)"),
                  8, 8, 0.5);
  return canvas.Finish();
}

}  // namespace

std::vector<std::string> WritePlanPictures(const model::SceneObject& object,
                                           const planning::GraspScene& scene,
                                           const planning::ObjectPlan& plan,
                                           const hand::HandModel& hand, int top,
                                           const std::string& out_dir) {
  std::vector<std::string> written;
  const auto dir = std::filesystem::path(out_dir);
  const std::string candidates = (dir / (object.name + "_candidates.png")).string();
  viz::WritePng(candidates, CandidatesPicture(object, plan));
  written.push_back(candidates);
  std::vector<viz::Image> panels;
  for (int i = 0; i < std::min<int>(top, plan.ranked.size()); ++i) {
    panels.push_back(GraspPanel(scene, plan.ranked[i], hand, i + 1));
  }
  if (!panels.empty()) {
    const std::string best = (dir / (object.name + "_best.png")).string();
    viz::WritePng(best, viz::Tile(panels, panels.size() > 3 ? 3 : static_cast<int>(panels.size())));
    written.push_back(best);
  }
  return written;
}

}  // namespace app
