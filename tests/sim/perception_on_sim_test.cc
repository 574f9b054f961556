// The generator's clouds through the perception stages that exist: the support plane found in a
// generated cloud is the truth's table top, and the flat clutter item falls below its height
// filter.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "perception/clean_cloud.h"
#include "perception/clusters.h"
#include "perception/support_plane.h"
#include "sim/scene_generator.h"
#include "tests/sim/sim_test_util.h"

namespace sim {
namespace {

TEST(PerceptionOnSimTest, SupportPlaneIsTheTrueTableTop) {
  constexpr double kAngleTol = 1.0 * M_PI / 180;  // RANSAC on ~2 mm noise over a 0.5 m table
  constexpr double kOffsetTol = 0.003;
  for (int s = 0; s < 2; ++s) {
    const GeneratedScene g = GenerateScene(GeneratorOptions(), 900 + s);
    perception::PointCloud cloud;
    for (const auto& p : g.cloud.points)
      if (p.allFinite()) cloud.points.push_back(p);
    const perception::CleanResult clean = perception::CleanCloud(cloud);
    // The camera looks down at up to 70 deg, so the table's normal is up to 70 deg from the
    // optical frame's -y: FindSupport's default max_tilt of 45 deg would reject it.
    perception::SupportOptions so;
    so.max_tilt = 80.0 * M_PI / 180;
    const perception::SupportResult support = perception::FindSupport(clean.cloud, so);
    ASSERT_TRUE(support.found) << g.message << "\n" << support.message;
    // The truth: the table top z = 0 of T, in C, oriented toward the sensor (d > 0).
    const Eigen::Isometry3d X_CT = g.X_TC.inverse();
    const Eigen::Vector3d n_C = X_CT.linear().col(2);
    const double d = -n_C.dot(X_CT.translation());
    const double angle = std::acos(std::min(1.0, support.plane.head<3>().dot(n_C)));
    EXPECT_LT(angle, kAngleTol) << g.message;
    EXPECT_NEAR(support.plane[3], d, kOffsetTol) << g.message;
    const perception::ClusterResult clusters = perception::ClusterObjects(support.above);
    std::cout << "seed " << 900 + s << ": clean " << clean.message << "\n";
    std::cout << "seed " << 900 + s << ": " << g.truth_C.objects.size() << " true objects, "
              << g.truth_C.obstacles.size() - 1 << " clutter; perception: " << clusters.message
              << "\n";
    // Which true entry each object cluster is (the one most of its points lie on, within 1 cm).
    for (const auto& c : clusters.objects) {
      std::vector<const model::SceneObject*> entries;
      for (const auto& o : g.truth_C.objects) entries.push_back(&o);
      for (const auto& o : g.truth_C.obstacles) entries.push_back(&o);
      std::vector<int> votes(entries.size(), 0);
      for (const auto& p : c.points) {
        for (size_t e = 0; e < entries.size(); ++e) {
          if (sim_test::SurfaceDistance(*entries[e], p.cast<double>()) < 0.01) {
            ++votes[e];
            break;
          }
        }
      }
      const size_t best = std::max_element(votes.begin(), votes.end()) - votes.begin();
      std::cout << "  cluster of " << c.size() << " points: mostly " << entries[best]->name << " ("
                << votes[best] << ")\n";
    }
  }
}

}  // namespace
}  // namespace sim
