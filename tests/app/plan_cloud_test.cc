// plan CLOUD's obstacle cells: the table's own cells are dropped (the table box stands for them).

#include "app/plan_cloud.h"

#include <gtest/gtest.h>

#include <cmath>

namespace app {
namespace {

// A table tilted 20° about x, its top through (0, 0, 0.7); cells along its normal at `heights`.
struct TiltedTable {
  planning::SupportPlane plane;
  model::OccupiedVoxels cells;
  TiltedTable(const std::vector<double>& heights) {
    plane.p_W = Eigen::Vector3d(0, 0, 0.7);
    plane.nhat_W = Eigen::Vector3d(0, -std::sin(20 * M_PI / 180), std::cos(20 * M_PI / 180));
    const Eigen::Vector3d along(1, 0, 0);  // in the plane
    for (size_t i = 0; i < heights.size(); ++i) {
      cells.centers_W.push_back(plane.p_W + 0.01 * static_cast<double>(i) * along +
                                heights[i] * plane.nhat_W);
    }
  }
};

TEST(PlanCloudTest, DropTableCellsKeepsOnlyTheCellsACentimetreOrMoreAboveTheTable) {
  TiltedTable t({-0.012, -0.002, 0.0, 0.004, 0.0099, 0.0101, 0.03, 0.2});
  const std::vector<Eigen::Vector3d> above{t.cells.centers_W[5], t.cells.centers_W[6],
                                           t.cells.centers_W[7]};
  EXPECT_EQ(DropTableCells(t.plane, kTableCellsHeight, &t.cells), 5);
  EXPECT_EQ(t.cells.centers_W, above);  // in their order
  EXPECT_EQ(DropTableCells(t.plane, kTableCellsHeight, &t.cells), 0);
}

TEST(PlanCloudTest, AttachObstacleVoxelsDropsTheTableCellsOnlyWhenThereIsATable) {
  for (const bool table : {false, true}) {
    TiltedTable t({0.002, 0.004, 0.05});
    std::vector<perception::ObstacleMapResult> maps(1);
    maps[0].voxels_C = t.cells;
    std::vector<planning::GraspScene> scenes(1);
    AttachObstacleVoxels(&maps, &scenes, table ? std::optional(t.plane) : std::nullopt, 2);
    EXPECT_EQ(scenes[0].obstacle_voxels_W.size(), table ? 1u : 3u);
    EXPECT_TRUE(scenes[0].obstacle_voxels_built);
    if (table) {
      EXPECT_NE(maps[0].message.find("2 of the table's cells dropped"), std::string::npos);
    }
  }
  std::vector<perception::ObstacleMapResult> maps(2);
  std::vector<planning::GraspScene> scenes(1);
  EXPECT_THROW(AttachObstacleVoxels(&maps, &scenes, std::nullopt, 1), std::invalid_argument);
}

}  // namespace
}  // namespace app
