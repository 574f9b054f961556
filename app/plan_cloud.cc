#include "app/plan_cloud.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <future>
#include <iomanip>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "app/cloud_pictures.h"
#include "app/pictures.h"
#include "model/atomic_file.h"
#include "model/parallel_for.h"
#include "perception/obstacle_map.h"
#include "perception/scene_fit.h"
#include "planning/friction.h"

namespace app {
namespace {

namespace fs = std::filesystem;

// The object material that grips the hand's contact links least (the first by name at ties): a
// cloud does not tell the material, and the fit assumes plastic.
std::string SlipperiestMaterial(const hand::HandModel& hand) {
  std::string best;
  double best_mu = 0;
  for (const auto& m : planning::KnownMaterials()) {
    if (m == "frictionless") continue;
    double mu = std::numeric_limits<double>::infinity();
    for (const auto& link : hand.links()) {
      if (link.can_contact) mu = std::min(mu, planning::FrictionCoefficient(link.material, m));
    }
    if (best.empty() || mu < best_mu) best = m, best_mu = mu;
  }
  return best;
}

CloudView ViewOf(const perception::SceneFitResult& fit) {
  CloudView v;
  v.points_C.reserve(fit.cloud.size());
  v.colors.reserve(fit.cloud.size());
  for (size_t i = 0; i < fit.cloud.size(); ++i) {
    v.points_C.push_back(fit.cloud.points[i].cast<double>());
    const int l = fit.labels[i];
    viz::Color c{150, 150, 150};
    if (l == perception::kSupport) c = viz::Color{196, 172, 132};
    if (l >= 0) {
      const viz::Color o = ObjectColor(l);
      c = viz::Color{static_cast<uint8_t>((o.r + 255) / 2), static_cast<uint8_t>((o.g + 255) / 2),
                     static_cast<uint8_t>((o.b + 255) / 2)};
    }
    v.colors.push_back(c);
  }
  return v;
}

}  // namespace

Eigen::AlignedBox3d RegionOfInterest(const planning::GraspScene& scene, double margin) {
  Eigen::AlignedBox3d roi = scene.object_W.Bounds();
  roi.min().array() -= margin;
  roi.max().array() += margin;
  return roi;
}

planning::ObjectPlan PlanFittedObject(const model::Scene& fitted, const model::Scene& tested, int t,
                                      const planning::GraspScene& scene,
                                      const hand::HandModel& hand,
                                      const planning::PlannerOptions& options,
                                      const CloudPlanSettings& cs, const MeshCache* cache) {
  planning::ObjectPlan plan = PlanOne(fitted.objects.at(t), scene, hand, options);
  if (cs.ranking == "robust") {
    // The same grasps on the object's other model (its primitives if the plan touched the
    // reconstructed mesh, and the other way round), made of the slipperiest material; the same
    // obstacles.
    model::Scene other = tested;
    const bool on_primitives = cs.object_mesh == "primitives";
    other.objects[t].mesh_path = on_primitives ? fitted.objects[t].mesh_path : "";
    other.objects[t].material = SlipperiestMaterial(hand);
    planning::GraspScene check = MakeGraspScene(other, other.objects[t], cache);
    check.obstacle_voxels_W = scene.obstacle_voxels_W;
    check.obstacle_voxels_built = scene.obstacle_voxels_built;  // built once for both
    // The same obstacles (only object t differs between the scenes), built once for both.
    if (check.obstacles_W.size() == scene.obstacles_W.size()) {
      check.obstacles_built = scene.obstacles_built;
    }
    // The check again with only the scene's obstacles (the table), without the other objects'
    // meshes and the voxels, whose shapes the cloud tells least (MakeGraspScene lists the other
    // objects first, then the scene's obstacles).
    planning::GraspScene bare = check;
    const auto others = static_cast<std::ptrdiff_t>(
        bare.obstacles_W.size() - std::min(bare.obstacles_W.size(), tested.obstacles.size()));
    bare.obstacles_W.erase(bare.obstacles_W.begin(), bare.obstacles_W.begin() + others);
    if (bare.obstacles_built.size() == check.obstacles_W.size()) {
      auto& built = bare.obstacles_built;
      built.erase(built.begin(), built.begin() + others);
    } else {
      bare.obstacles_built.clear();
    }
    bare.obstacle_voxels_W = {};
    bare.obstacle_voxels_built = nullptr;
    // Nothing to leave out (one object, no voxels): the bare check would be the check.
    const bool same = others == 0 && check.obstacle_voxels_W.empty();
    planning::CrossCheckAndRank(hand, std::move(check),
                                on_primitives ? "reconstructed" : "primitives", options, &plan,
                                same ? std::nullopt : std::make_optional(std::move(bare)));
  }
  return plan;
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

void AddCloudPlanSettings(CLI::App* sub, CloudPlanSettings* s) {
  AddCloudSettings(sub, &s->cloud);
  sub->add_option("--octree-resolution", s->octree_resolution,
                  "Edge of the obstacle octree's voxels (m), for clouds")
      ->capture_default_str();
  sub->add_option(
         "--unknown", s->unknown,
         "For clouds: the octree's unknown space behind obstacles is occupied (default) or "
         "free")
      ->check(CLI::IsMember({"occupied", "free"}))
      ->capture_default_str();
  sub->add_option("--object-mesh", s->object_mesh,
                  "For clouds: test grasps on the reconstructed mesh (default) or on the fitted "
                  "primitives")
      ->check(CLI::IsMember({"reconstructed", "primitives"}))
      ->capture_default_str();
  sub->add_option("--ranking", s->ranking,
                  "For clouds: rank by the worse epsilon of each force-closure grasp on the "
                  "reconstructed mesh and on the fitted primitives (robust, default) or by the "
                  "tested model's alone (mesh)")
      ->check(CLI::IsMember({"robust", "mesh"}))
      ->capture_default_str();
}

int PlanCloud(const std::string& path, const PlanSettings& s, const CloudPlanSettings& cs) {
  const hand::HandModel hand = LoadHand(s.hand_dir, s.hand_material);
  planning::PlannerOptions options = MakePlannerOptions(s);
  // The fit's options first: they name --max-range and --voxel-size when those are bad.
  perception::SceneFitOptions fit_options = MakeFitOptions(cs.cloud, s.seed);
  fit_options.threads = options.threads;
  perception::ObstacleMapOptions map_options;
  map_options.resolution = cs.octree_resolution;
  map_options.max_range = cs.cloud.max_range;
  map_options.unknown_occupied = cs.unknown == "occupied";
  map_options.threads = options.threads;
  std::string error;
  if (!map_options.IsValid(&error)) throw std::invalid_argument("--octree-resolution: " + error);

  perception::SceneFitResult fit = perception::FitSceneFile(path, fit_options);
  std::cout << fit.message << "\n";
  map_options.sensor_C = fit.sensor_C;  // the rays start where the sensor was
  if (fit.scene.objects.empty()) {
    throw std::runtime_error(path + ": no graspable object found (" + fit.clusters.message + ")");
  }
  const std::vector<int> targets = SelectTargets(fit.scene, path, s.object);
  if (s.support) options.generation.support = SupportOf(fit.scene);
  fs::create_directories(s.out_dir);

  // The meshes first (scene.yaml names them), then the scene. Each mesh is read back once for all
  // the grasp scenes.
  MeshCache meshes;
  for (size_t i = 0; i < fit.objects.size(); ++i) {
    const std::string mesh_path = (fs::absolute(s.out_dir) / (fit.scene.objects[i].name + ".ply"))
                                      .lexically_normal()
                                      .string();
    model::WriteFileAtomically(
        mesh_path, [&](std::ostream& out) { model::WritePly(out, fit.objects[i].mesh.mesh_C); },
        true);
    fit.scene.objects[i].mesh_path = mesh_path;
    // As the file holds it (single-precision vertices), so that the plan is the one a plan of
    // scene.yaml gives.
    meshes[mesh_path] = model::ReadPly(mesh_path);
  }
  const std::string scene_path = (fs::path(s.out_dir) / "scene.yaml").string();
  model::WriteScene(fit.scene, scene_path);

  std::vector<planning::ObjectPlan> plans;
  std::vector<planning::GraspScene> grasp_scenes;
  model::Scene tested = fit.scene;
  if (cs.object_mesh == "primitives") {
    for (auto& o : tested.objects) o.mesh_path.clear();
  }
  // One cast of the scene's rays serves every target's obstacle map, built beside the meshes'
  // collision trees.
  for (int t : targets) grasp_scenes.push_back(MakeGraspScene(tested, tested.objects[t], &meshes));
  const auto t0 = std::chrono::steady_clock::now();
  SceneObstacles obstacles =
      BuildSceneObstacles(fit.cloud, fit.labels, tested, targets, map_options, cs.roi_margin,
                          SupportOf(fit.scene), &grasp_scenes, &meshes, options.threads);
  const double seconds_obstacles =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<perception::ObstacleMapResult>& maps = obstacles.maps;
  for (size_t i = 0; i < targets.size(); ++i) {
    const int t = targets[i];
    std::cout << fit.scene.objects[t].name << " obstacles: " << maps[i].message << "\n";
    if (targets.size() == 1) maps[i].map.WriteBt((fs::path(s.out_dir) / "obstacles.bt").string());
    plans.push_back(
        PlanFittedObject(fit.scene, tested, t, grasp_scenes[i], hand, options, cs, &meshes));
  }
  if (targets.size() > 1) {
    // One file for all: the map of everything that is not an object.
    obstacles.scene_map->MapFor(-1).WriteBt((fs::path(s.out_dir) / "obstacles.bt").string());
  }
  std::cout << std::fixed << std::setprecision(3) << "\nfit "
            << fit.seconds_load + fit.seconds_clean + fit.seconds_support + fit.seconds_cluster +
                   fit.seconds_fit
            << " s, meshes " << fit.seconds_mesh << " s, obstacles " << seconds_obstacles
            << " s (tasks side by side: octrees " << obstacles.seconds_octrees
            << " s, collision trees " << obstacles.seconds_meshes << " s)\n\n"
            << std::defaultfloat;
  PrintPlans(plans, s.top);
  std::cout << "\nwrote " << WriteGraspsFile(fit.scene, path, s, plans, hand) << "\n";
  std::cout << "wrote " << scene_path << ", " << (fs::path(s.out_dir) / "obstacles.bt").string()
            << " and the object meshes\n";
  if (s.pictures) {
    const CloudView view = ViewOf(fit);
    const std::string fit_png = (fs::path(s.out_dir) / "fit.png").string();
    // The fit's picture and each object's, side by side on the threads (each its own file).
    std::vector<std::string> written(plans.size() + 1);
    model::ParallelFor(static_cast<int>(written.size()), options.threads, [&](int i) {
      if (i == 0) {
        WriteFitPicture(view, fit.scene, fit_png);
        written[0] = fit_png;
        return;
      }
      written[i] =
          WriteCloudGraspPictures(view, fit.scene.objects[targets[i - 1]], grasp_scenes[i - 1],
                                  plans[i - 1], hand, s.top, s.out_dir);
    });
    for (const auto& w : written) {
      if (!w.empty()) std::cout << "wrote " << w << "\n";
    }
  }
  return 0;
}

}  // namespace app
