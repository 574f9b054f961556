#include "pipeline/scene_obstacles.h"

#include <algorithm>
#include <chrono>
#include <future>
#include <memory>
#include <stdexcept>

#include "model/parallel_for.h"

namespace pipeline {

Eigen::AlignedBox3d RegionOfInterest(const planning::GraspScene& scene, double margin) {
  Eigen::AlignedBox3d roi = scene.object_W.Bounds();
  roi.min().array() -= margin;
  roi.max().array() += margin;
  return roi;
}

namespace {

// Object and obstacle i of `tested` (objects first, then obstacles: MakeGraspScene's order).
const model::SceneObject& SceneMesh(const model::Scene& tested, int i) {
  const int objects = static_cast<int>(tested.objects.size());
  return i < objects ? tested.objects[i] : tested.obstacles[static_cast<size_t>(i - objects)];
}

// The collision tree of mesh i (SceneMesh); the targets' also for distances.
std::shared_ptr<const planning::CollisionMesh> BuildSceneMesh(const model::Scene& tested,
                                                              const std::vector<bool>& target,
                                                              int i, const MeshCache* cache) {
  const bool distances = i < static_cast<int>(target.size()) && target[i];
  return planning::BuildCollisionMesh(ObjectMesh(SceneMesh(tested, i), cache), distances);
}

std::vector<bool> TargetFlags(const model::Scene& tested, const std::vector<int>& targets) {
  std::vector<bool> target(tested.objects.size(), false);
  for (int t : targets) target.at(t) = true;
  return target;
}

// Each target's scene gets every tree but its own object's as obstacles.
void ShareCollisionMeshes(const std::vector<std::shared_ptr<const planning::CollisionMesh>>& built,
                          const std::vector<int>& targets,
                          std::vector<planning::GraspScene>* scenes) {
  for (size_t i = 0; i < targets.size(); ++i) {
    planning::GraspScene& s = (*scenes)[i];
    s.object_built = built.at(targets[i]);
    s.obstacles_built.clear();
    for (int j = 0; j < static_cast<int>(built.size()); ++j) {
      if (j != targets[i]) s.obstacles_built.push_back(built[j]);
    }
  }
}

void CheckScenes(const char* who, size_t scenes, size_t targets) {
  if (scenes != targets) {
    throw std::invalid_argument(std::string(who) + ": one grasp scene per target; got " +
                                std::to_string(scenes) + " for " + std::to_string(targets));
  }
}

}  // namespace

void AttachCollisionMeshes(const model::Scene& tested, const std::vector<int>& targets,
                           std::vector<planning::GraspScene>* scenes, const MeshCache* cache,
                           int threads) {
  CheckScenes("AttachCollisionMeshes", scenes->size(), targets.size());
  const std::vector<bool> target = TargetFlags(tested, targets);
  std::vector<std::shared_ptr<const planning::CollisionMesh>> built(tested.objects.size() +
                                                                    tested.obstacles.size());
  model::ParallelFor(static_cast<int>(built.size()), threads,
                     [&](int i) { built[i] = BuildSceneMesh(tested, target, i, cache); });
  ShareCollisionMeshes(built, targets, scenes);
}

int DropTableCells(const planning::SupportPlane& table, double height,
                   model::OccupiedVoxels* voxels) {
  auto& c = voxels->centers_W;
  const auto kept = std::remove_if(c.begin(), c.end(), [&](const Eigen::Vector3d& p) {
    return (p - table.p_W).dot(table.nhat_W) < height;
  });
  const int dropped = static_cast<int>(c.end() - kept);
  c.erase(kept, c.end());
  return dropped;
}

namespace {

// The voxels of `map` into `scene`, without the table's cells when there is a table.
void AttachVoxels(const std::optional<planning::SupportPlane>& table,
                  perception::ObstacleMapResult* map, planning::GraspScene* scene) {
  if (table) {
    const int dropped = DropTableCells(*table, kTableCellsHeight, &map->voxels_C);
    map->message += "; " + std::to_string(dropped) + " of the table's cells dropped";
  }
  scene->obstacle_voxels_W = std::move(map->voxels_C);
  scene->obstacle_voxels_built = planning::BuildVoxelObstacles(scene->obstacle_voxels_W);
}

}  // namespace

void AttachObstacleVoxels(std::vector<perception::ObstacleMapResult>* maps,
                          std::vector<planning::GraspScene>* scenes,
                          const std::optional<planning::SupportPlane>& table, int threads) {
  if (maps->size() != scenes->size()) {
    throw std::invalid_argument("AttachObstacleVoxels: one grasp scene per map; got " +
                                std::to_string(scenes->size()) + " for " +
                                std::to_string(maps->size()));
  }
  model::ParallelFor(static_cast<int>(maps->size()), threads,
                     [&](int i) { AttachVoxels(table, &(*maps)[i], &(*scenes)[i]); });
}

SceneObstacles BuildSceneObstacles(const perception::PointCloud& cloud,
                                   const std::vector<int>& labels, const model::Scene& tested,
                                   const std::vector<int>& targets,
                                   perception::ObstacleMapOptions map_options, double roi_margin,
                                   const std::optional<planning::SupportPlane>& table,
                                   std::vector<planning::GraspScene>* scenes,
                                   const MeshCache* cache, int threads) {
  CheckScenes("BuildSceneObstacles", scenes->size(), targets.size());
  SceneObstacles out;
  map_options.threads = threads;
  const std::vector<bool> target = TargetFlags(tested, targets);
  const int meshes = static_cast<int>(tested.objects.size() + tested.obstacles.size());
  const int maps = static_cast<int>(targets.size());
  std::vector<std::shared_ptr<const planning::CollisionMesh>> built(meshes);
  out.maps.resize(maps);
  std::vector<double> seconds(1 + meshes + maps, 0.0);
  // Tasks: the scene's octree (first: every target's map waits for it), each mesh's collision
  // tree, then each target's map and voxels. Task 0 is taken first and waits for nothing, so a
  // target's task waits at most for the cast to end; its error is the one rethrown.
  std::promise<void> cast;
  const std::shared_future<void> cast_done = cast.get_future().share();
  model::ParallelFor(1 + meshes + maps, threads, [&](int i) {
    auto t0 = std::chrono::steady_clock::now();
    if (i == 0) {
      try {
        out.scene_map.emplace(cloud, labels, map_options);
        cast.set_value();
      } catch (...) {
        cast.set_exception(std::current_exception());
        throw;
      }
    } else if (i <= meshes) {
      built[i - 1] = BuildSceneMesh(tested, target, i - 1, cache);
    } else {
      const int j = i - 1 - meshes;
      cast_done.wait();
      if (!out.scene_map) return;
      t0 = std::chrono::steady_clock::now();  // the map's own time, not the wait
      // The target's tree only when it is the one written (a single target).
      out.maps[j] =
          out.scene_map->For(targets[j], RegionOfInterest((*scenes)[j], roi_margin), maps == 1);
      AttachVoxels(table, &out.maps[j], &(*scenes)[j]);
    }
    seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  ShareCollisionMeshes(built, targets, scenes);
  for (int i = 0; i < 1 + meshes + maps; ++i) {
    (i >= 1 && i <= meshes ? out.seconds_meshes : out.seconds_octrees) += seconds[i];
  }
  return out;
}

}  // namespace pipeline
