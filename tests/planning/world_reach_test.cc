// The shipped workbench worlds (data/worlds/workbench_*.yaml): the arm's base stands clear of the
// bench, and the Puma reaches each object's centre from above and from the side with the
// Barrett palm 0.1 m away, its links clear of the bench, the two other obstacles and the object.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "arm/arm_model.h"
#include "model/pose.h"
#include "model/scene.h"
#include "planning/arm_reach.h"
#include "tests/common/test_util.h"

namespace planning {
namespace {

namespace fs = std::filesystem;

constexpr double kPalmDistance = 0.1;     // m from the object's centre to the palm origin
constexpr double kPoseTol = 1e-9;         // FK after IK: roundoff only
constexpr double kLowestSidePalm = 0.05;  // m above the bench: the palm's radius and 5 mm

struct World {
  model::Scene scene;
  std::string arm_model;
  Eigen::Isometry3d X_WB, X_FH;
};

World LoadWorld(const std::string& name) {
  const fs::path path = fs::path(PRIMGRASP_DATA_DIR) / "worlds" / ("workbench_" + name + ".yaml");
  World w;
  w.scene = model::LoadScene(path.string());
  if (!w.scene.arm) throw std::runtime_error(path.string() + ": no arm");
  w.arm_model = w.scene.arm->model;
  w.X_WB = w.scene.arm->X_WB;
  w.X_FH = w.scene.arm->X_FH;
  return w;
}

// The obstacles the arm must miss: every obstacle's primitives and the object's own.
std::vector<model::Primitive> ArmObstacles(const model::Scene& scene) {
  std::vector<model::Primitive> out;
  for (const auto* list : {&scene.obstacles, &scene.objects}) {
    for (const auto& entry : *list)
      out.insert(out.end(), entry.primitives.begin(), entry.primitives.end());
  }
  return out;
}

// The palm kPalmDistance from c, approaching c along `approach_W`.
Eigen::Isometry3d PalmFacing(const Eigen::Vector3d& c, const Eigen::Vector3d& approach_W) {
  const Eigen::Vector3d z = approach_W.normalized();
  const Eigen::Vector3d x_hint =
      std::abs(z.z()) > 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear() = model::RotationFromZX(z, x_hint);
  X_WH.translation() = c - kPalmDistance * z;
  return X_WH;
}

class WorkbenchTest : public ::testing::TestWithParam<std::string> {};

TEST_P(WorkbenchTest, PumaReachesTheObjectFromAboveAndFromTheSide) {
  const World w = LoadWorld(GetParam());
  ASSERT_EQ(w.scene.objects.size(), 1u);
  ASSERT_EQ(w.scene.obstacles.size(), 3u);  // the bench and two others
  const arm::ArmModel puma = arm::ArmModel::Load(arm::BundledArmDir(w.arm_model));
  const ArmReach reach(puma, w.X_WB, w.X_FH, {}, ArmObstacles(w.scene));

  // The arm stands clear: nothing touches it in its zero posture (upper arm level, forearm up).
  EXPECT_TRUE(reach.CollidingLinks(arm::JointVector::Zero()).empty());
  // The shoulder is above the bench top, 0.5-0.7 m from the object.
  const model::SceneObject& object = w.scene.objects[0];
  const Eigen::Vector3d c = object.center_of_mass_W.value_or(model::VolumeCentroid(object));
  const Eigen::Vector3d p_WB = w.X_WB.translation();
  EXPECT_GT(p_WB.z(), 0.0);
  const double distance = std::hypot(c.x() - p_WB.x(), c.y() - p_WB.y());
  EXPECT_GE(distance, 0.5);
  EXPECT_LE(distance, 0.7);

  const Eigen::Vector3d toward =
      Eigen::Vector3d(c.x() - p_WB.x(), c.y() - p_WB.y(), 0).normalized();
  struct Approach {
    std::string name;
    Eigen::Vector3d direction_W;
  };
  const Approach approaches[] = {{"above", -Eigen::Vector3d::UnitZ()},
                                 {"the arm's side", toward},
                                 {"-y", Eigen::Vector3d::UnitY()},
                                 {"+y", -Eigen::Vector3d::UnitY()}};
  int sides = 0;
  for (const Approach& a : approaches) {
    SCOPED_TRACE(GetParam() + " from " + a.name);
    const bool above = a.name == "above";
    // From the side the palm centre can be no lower than the palm's radius (44.5 mm) above the
    // bench, or the hand itself would be in the bench.
    const Eigen::Vector3d target(c.x(), c.y(), above ? c.z() : std::max(c.z(), kLowestSidePalm));
    const Eigen::Isometry3d X_WH = PalmFacing(target, a.direction_W);
    ReachStats stats;
    const auto solution = reach.Reach(X_WH, nullptr, &stats);
    std::cout << GetParam() << " from " << a.name << ": "
              << (solution ? arm::ToString(solution->q) : std::string("unreachable")) << " ("
              << stats.collision_free << " free of " << stats.within_limits << " within limits, "
              << stats.ik_solutions << " IK)\n";
    if (solution) {
      EXPECT_TRUE(testing_util::IsometryNear(w.X_WB * puma.ForwardKinematics(solution->q) * w.X_FH,
                                             X_WH, kPoseTol, kPoseTol));
      EXPECT_TRUE(reach.CollidingLinks(solution->q).empty());
      sides += above ? 0 : 1;
    }
    // Above always; from the arm's side unless the object fills that line (the airplane's
    // fuselage lies along it, so its flange would be inside the fuselage).
    if (above || (a.name == "the arm's side" && GetParam() != "airplane")) {
      EXPECT_TRUE(solution.has_value()) << "IK " << stats.ik_solutions << ", within limits "
                                        << stats.within_limits << ", free " << stats.collision_free;
    }
  }
  EXPECT_GE(sides, 1);
}

INSTANTIATE_TEST_SUITE_P(Worlds, WorkbenchTest,
                         ::testing::Values("mug", "phone", "flask", "airplane"));

}  // namespace
}  // namespace planning
