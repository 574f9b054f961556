// Writes a demo picture (two panels) to the path given, default /tmp/viz_demo.png: a cylinder with
// grasp start positions drawn as in Fig. 4 of Miller et al. 2003, and a box, two overlapping grey
// blocks and a point cloud under a translucent fitted sphere.

#include <cmath>
#include <exception>
#include <iostream>
#include <random>

#include "model/mesh.h"
#include "model/shapes.h"
#include "viz/canvas.h"

namespace {

model::TriangleMesh Posed(const model::Shape& shape, const Eigen::Vector3d& p_W) {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.translation() = p_W;
  return model::Tessellate(shape, 48).Transformed(X_WP);
}

viz::Image GraspPanel() {
  const double radius = 0.04, height = 0.16;
  const viz::Camera camera =
      viz::Camera::Fit(Eigen::AlignedBox3d(Eigen::Vector3d(-0.095, -0.095, -0.08),
                                           Eigen::Vector3d(0.095, 0.095, 0.16)),
                       Eigen::Vector3d(-1, -0.6, -0.5), Eigen::Vector3d::UnitZ(), 480, 480);
  viz::Canvas canvas(camera);
  canvas.DrawMesh(model::Tessellate(model::Cylinder(radius, height), 48),
                  viz::Color{120, 160, 215});
  const viz::Color ball{230, 200, 40}, approach{200, 50, 40}, thumb{40, 150, 60};
  const double offset = 0.05;  // m from the surface to the palm start position
  for (int k = 0; k < 8; ++k) {
    const double a = 2 * M_PI * k / 8;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0);
    for (const double z : {-0.04, 0.04}) {
      const Eigen::Vector3d p = (radius + offset) * radial + z * Eigen::Vector3d::UnitZ();
      canvas.DrawBall(p, 0.006, ball);
      canvas.DrawArrow(p, p - 0.04 * radial, approach);
      canvas.DrawArrow(p, p + 0.025 * Eigen::Vector3d::UnitZ(), thumb, 2);
    }
  }
  const Eigen::Vector3d top(0, 0, height / 2 + offset);
  canvas.DrawBall(top, 0.006, ball);
  canvas.DrawArrow(top, top - 0.04 * Eigen::Vector3d::UnitZ(), approach);
  canvas.DrawArrow(top, top + 0.025 * Eigen::Vector3d::UnitX(), thumb, 2);
  canvas.DrawArrow(top, top + 0.025 * Eigen::Vector3d::UnitY(), thumb, 2);
  canvas.DrawText("cylinder r=0.04 h=0.16: 19 grasp starts", 10, 10);
  return canvas.Finish();
}

viz::Image ScenePanel() {
  const viz::Camera camera =
      viz::Camera::LookAt(Eigen::Vector3d(0.3, -0.4, 0.3), Eigen::Vector3d(0, 0, 0.03),
                          Eigen::Vector3d::UnitZ(), 480, 480, 0.7);
  viz::Canvas canvas(camera);
  canvas.DrawMesh(Posed(model::Box(0.12, 0.08, 0.08), {0, 0, 0.04}), viz::Color{210, 120, 60});
  // Two overlapping blocks of one colour: the outline tells them apart.
  canvas.DrawMesh(Posed(model::Box(0.06, 0.06, 0.04), {0.12, -0.08, 0.02}),
                  viz::Color{170, 170, 170});
  canvas.DrawMesh(Posed(model::Box(0.03, 0.03, 0.06), {0.10, -0.12, 0.03}),
                  viz::Color{170, 170, 170});
  // A noisy sampled sphere surface as the "cloud", and the fitted sphere over it, translucent.
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.002);
  std::uniform_real_distribution<double> uni(-1, 1);
  const Eigen::Vector3d centre(-0.02, 0.12, 0.05);
  std::vector<Eigen::Vector3d> cloud;
  while (cloud.size() < 3000) {
    const Eigen::Vector3d d(uni(rng), uni(rng), uni(rng));
    if (d.norm() > 1 || d.norm() < 1e-3) continue;
    cloud.push_back(centre + (0.05 + noise(rng)) * d.normalized());
  }
  canvas.DrawPoints(cloud, {viz::Color{40, 40, 40}}, 1);
  canvas.DrawMesh(Posed(model::Sphere(0.05), centre), viz::Color{80, 170, 90}, 0.5);
  const Eigen::Vector3d o(-0.12, -0.12, 0);
  canvas.DrawArrow(o, o + Eigen::Vector3d(0.1, 0, 0), {200, 40, 40});
  canvas.DrawArrow(o, o + Eigen::Vector3d(0, 0.1, 0), {40, 160, 40});
  canvas.DrawArrow(o, o + Eigen::Vector3d(0, 0, 0.1), {40, 60, 200});
  canvas.DrawText("box, blocks, cloud + translucent sphere\nworld axes x y z", 10, 10);
  return canvas.Finish();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "/tmp/viz_demo.png";
  try {
    viz::WritePng(path, viz::Tile({GraspPanel(), ScenePanel()}, 2));
  } catch (const std::exception& e) {
    std::cerr << "primgrasp_viz_demo: " << e.what() << "\n";
    return 1;
  }
  std::cout << "wrote " << path << "\n";
  return 0;
}
