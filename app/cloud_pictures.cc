#include "app/cloud_pictures.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "viz/camera.h"
#include "viz/canvas.h"

namespace app {
namespace {

// The depth camera the clouds come from (640 x 480, f = 525 px, REP 103 optical frame C).
constexpr double kF = 525, kCx = 319.5, kCy = 239.5;

// A camera at the sensor origin, looking as the sensor does, zoomed on the pixels where `box_C`
// lands (plus a margin), `width` x `height` pixels.
viz::Camera SensorCrop(const Eigen::AlignedBox3d& box_C, int width, int height) {
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p = box_C.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
    const double z = std::max(p.z(), 0.05);
    u0 = std::min(u0, kF * p.x() / z + kCx);
    u1 = std::max(u1, kF * p.x() / z + kCx);
    v0 = std::min(v0, kF * p.y() / z + kCy);
    v1 = std::max(v1, kF * p.y() / z + kCy);
  }
  // Grow by 15%, then to the output's aspect ratio.
  const double cu = 0.5 * (u0 + u1), cv = 0.5 * (v0 + v1);
  double w = std::max(20.0, 1.15 * (u1 - u0)), h = std::max(15.0, 1.15 * (v1 - v0));
  const double aspect = static_cast<double>(width) / height;
  if (w / h > aspect) h = w / aspect; else w = h * aspect;
  viz::Camera c;  // X_WC = identity: the pictures are drawn in the sensor frame itself
  c.width = width;
  c.height = height;
  c.fx = c.fy = kF * width / w;
  // A pixel centre u of the sensor's image lands on (u - (cu - w/2)) * width / w - 0.5.
  c.cx = (kCx - (cu - w / 2)) * width / w - 0.5;
  c.cy = (kCy - (cv - h / 2)) * height / h - 0.5;
  return c;
}

void DrawCloud(viz::Canvas* canvas, const CloudView& cloud) {
  canvas->DrawPoints(cloud.points_C, cloud.colors, 1);
}

std::string Fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

}  // namespace

viz::Color ObjectColor(int i) {
  static const viz::Color kColors[] = {{52, 101, 164}, {214, 96, 77},  {90, 160, 70},
                                       {150, 90, 180}, {200, 140, 20}, {32, 150, 160}};
  return kColors[i % 6];
}

void WriteFitPicture(const CloudView& cloud, const model::Scene& fitted, const std::string& path) {
  Eigen::AlignedBox3d box;
  for (const auto& o : fitted.objects) box.extend(model::PrimitivesMesh(o).Bounds());
  if (box.isEmpty()) {
    for (const auto& p : cloud.points_C) box.extend(p);
  }
  if (box.isEmpty()) box.extend(Eigen::Vector3d(0, 0, 1));
  viz::Canvas canvas(SensorCrop(box, 960, 720));
  DrawCloud(&canvas, cloud);
  for (size_t i = 0; i < fitted.objects.size(); ++i) {
    canvas.DrawMesh(model::PrimitivesMesh(fitted.objects[i]), ObjectColor(static_cast<int>(i)),
                    0.55);
  }
  canvas.DrawText("fitted primitives over the cloud, seen from the sensor", 10, 10, 0.6);
  int y = 38;
  for (size_t i = 0; i < fitted.objects.size(); ++i) {
    const auto& o = fitted.objects[i];
    std::string line = o.name + ":";
    for (const auto& p : o.primitives) line += " " + model::TypeName(p.shape);
    canvas.DrawText(line, 10, y, 0.55, ObjectColor(static_cast<int>(i)));
    y += 22;
  }
  viz::WritePng(path, canvas.Finish());
}

std::string WriteCloudGraspPictures(const CloudView& cloud, const model::SceneObject& object,
                                    const planning::GraspScene& scene,
                                    const planning::ObjectPlan& plan, const hand::HandModel& hand,
                                    int top, const std::string& out_dir) {
  std::vector<viz::Image> panels;
  for (int i = 0; i < std::min<int>(top, plan.ranked.size()); ++i) {
    const auto& g = plan.ranked[i];
    const model::TriangleMesh hand_C = hand::PosedHandMesh(hand, g.closed).Transformed(g.X_WH);
    Eigen::AlignedBox3d box = scene.object_W.Bounds();
    box.extend(hand_C.Bounds());
    viz::Canvas canvas(SensorCrop(box, 480, 360));
    DrawCloud(&canvas, cloud);
    canvas.DrawMesh(scene.object_W, viz::Color{120, 170, 215}, 0.6);
    canvas.DrawMesh(hand_C);
    for (const auto& c : g.contacts) canvas.DrawBall(c.contact.p_W, 0.004, viz::Color{220, 30, 30});
    canvas.DrawText(object.name + " #" + std::to_string(i + 1) + "  eps " +
                        Fixed(g.quality.epsilon, 3) + "  " + g.candidate.rule +
                        (g.quality.force_closure ? "" : "  (no F-C)"),
                    8, 8, 0.5);
    panels.push_back(canvas.Finish());
  }
  if (panels.empty()) return "";
  const std::string path =
      (std::filesystem::path(out_dir) / (object.name + "_best.png")).string();
  viz::WritePng(path, viz::Tile(panels, std::min<int>(3, panels.size())));
  return path;
}

}  // namespace app
