#include "pipeline/plan_cloud.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "pipeline/plan_scene.h"
#include "planning/friction.h"

namespace pipeline {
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

// What a plan of a cloud runs with, made and checked before any work: the planner's options,
// then the fit's (they name --max-range and --voxel-size when those are bad), then the octree's.
struct CloudRun {
  planning::PlannerOptions planner;
  perception::SceneFitOptions fit;
  perception::ObstacleMapOptions map;
};

CloudRun MakeCloudRun(const PlanOptions& s, const CloudPlanOptions& cs) {
  CloudRun run;
  run.planner = MakePlannerOptions(s);
  run.fit = MakeFitOptions(cs.cloud, s.seed);
  run.fit.threads = run.planner.threads;
  run.map.resolution = cs.octree_resolution;
  run.map.max_range = cs.cloud.max_range;
  run.map.unknown_occupied = cs.unknown == "occupied";
  run.map.threads = run.planner.threads;
  std::string error;
  if (!cs.IsValid(&error)) throw std::invalid_argument("CloudPlanOptions: " + error);
  if (!run.map.IsValid(&error)) throw std::invalid_argument(error);
  return run;
}

// The mesh as a PLY file holds it (model::WritePly writes single-precision vertices). Each
// coordinate is rounded by static_cast: Eigen 3.4 fuses cast<float>().cast<double>() of a
// Vector3d and leaves its vectorised coordinates (x and y) unrounded.
model::TriangleMesh AsWritten(const model::TriangleMesh& mesh) {
  const auto round = [](double x) { return static_cast<double>(static_cast<float>(x)); };
  model::TriangleMesh m;
  m.vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices)
    m.vertices.emplace_back(round(v.x()), round(v.y()), round(v.z()));
  m.triangles = mesh.triangles;
  return m;
}

// The plane object t of `fit` stands on: the table's, raised to the top face the fit stood it on
// (an object on another, or on an obstacle the image border cuts), under its centre of mass.
std::optional<planning::SupportPlane> FittedSupport(const perception::SceneFitResult& fit, int t) {
  const std::optional<Eigen::Vector4d>& plane = fit.objects[t].support_plane;
  if (plane && fit.support.found) {
    // The face's height above the table (both planes have the table's normal).
    const double up = fit.support.plane[3] - (*plane)[3];
    const std::optional<planning::SupportPlane> table = SupportOf(fit.scene);
    if (table && up > 0) {
      return RaisedSupport(*table, up, model::CenterOfMass(fit.scene.objects[t]));
    }
  }
  return SupportOf(fit.scene, fit.scene.objects[t]);
}

// The plan of a fitted cloud: everything after the fit.
CloudPlan PlanFit(perception::SceneFitResult fit, const std::string& source,
                  const hand::HandModel& hand, const PlanOptions& s, const CloudPlanOptions& cs,
                  CloudRun run) {
  CloudPlan out;
  const auto say = [&](std::string line) {
    if (cs.message) cs.message(line);
    out.messages.push_back(std::move(line));
  };
  planning::PlannerOptions& options = run.planner;
  run.map.sensor_C = fit.sensor_C;  // the rays start where the sensor was
  say(fit.message);
  if (fit.scene.objects.empty()) {
    throw std::runtime_error(source + ": no graspable object found (" + fit.clusters.message + ")");
  }
  out.targets = SelectTargets(fit.scene, source, s.object);
  const std::vector<int>& targets = out.targets;
  if (s.support) options.generation.support = SupportOf(fit.scene);

  // The meshes as scene.yaml names them, each held as its file holds it for all the grasp scenes.
  const fs::path mesh_dir = cs.mesh_dir.empty() ? fs::current_path() : fs::absolute(cs.mesh_dir);
  for (size_t i = 0; i < fit.objects.size(); ++i) {
    const std::string mesh_path =
        (mesh_dir / (fit.scene.objects[i].name + ".ply")).lexically_normal().string();
    fit.scene.objects[i].mesh_path = mesh_path;
    out.meshes[mesh_path] = AsWritten(fit.objects[i].mesh.mesh_C);
  }

  model::Scene& tested = out.tested;
  tested = fit.scene;
  if (cs.object_mesh == "primitives") {
    for (auto& o : tested.objects) o.mesh_path.clear();
  }
  // One cast of the scene's rays serves every target's obstacle map, built beside the meshes'
  // collision trees.
  std::vector<planning::GraspScene>& grasp_scenes = out.grasp_scenes;
  for (int t : targets) {
    grasp_scenes.push_back(MakeGraspScene(tested, tested.objects[t], &out.meshes));
  }
  const auto t0 = std::chrono::steady_clock::now();
  out.obstacles =
      BuildSceneObstacles(fit.cloud, fit.labels, tested, targets, run.map, cs.roi_margin,
                          SupportOf(fit.scene), &grasp_scenes, &out.meshes, options.threads);
  out.seconds_obstacles =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<perception::ObstacleMapResult>& maps = out.obstacles.maps;
  for (size_t i = 0; i < targets.size(); ++i) {
    const int t = targets[i];
    say(fit.scene.objects[t].name + " obstacles: " + maps[i].message);
    if (targets.size() == 1) out.obstacle_map.emplace(std::move(maps[i].map));
    planning::PlannerOptions own = options;  // on the plane it stands on
    if (s.support) own.generation.support = FittedSupport(fit, t);
    out.plans.push_back(PlanFittedObject(fit.scene, tested, t, grasp_scenes[i], hand, own, cs,
                                         &out.meshes, s.progress));
  }
  if (targets.size() > 1) {
    // One file for all: the map of everything that is not an object.
    out.obstacle_map.emplace(out.obstacles.scene_map->MapFor(-1));
  }
  out.fit = std::move(fit);
  return out;
}

}  // namespace

bool CloudPlanOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(octree_resolution >= kMinOctreeResolution && octree_resolution <= kMaxOctreeResolution)) {
    std::ostringstream m;
    m << "octree_resolution (--octree-resolution) must be in [" << kMinOctreeResolution << ", "
      << kMaxOctreeResolution << "] m; got " << octree_resolution;
    return fail(m.str());
  }
  if (unknown != "occupied" && unknown != "free") {
    return fail("unknown must be \"occupied\" or \"free\"; got \"" + unknown + "\"");
  }
  if (object_mesh != "reconstructed" && object_mesh != "primitives") {
    return fail("object_mesh must be \"reconstructed\" or \"primitives\"; got \"" + object_mesh +
                "\"");
  }
  if (ranking != "robust" && ranking != "mesh") {
    return fail("ranking must be \"robust\" or \"mesh\"; got \"" + ranking + "\"");
  }
  try {
    planning::RankingKeysWithout(ranking_without);
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  if (!ranking_without.empty() && ranking != "robust") {
    return fail("ranking_without is for ranking \"robust\"; got ranking \"" + ranking + "\"");
  }
  if (!std::isfinite(roi_margin) || roi_margin < 0) {
    return fail("roi_margin must be finite and >= 0; got " + std::to_string(roi_margin));
  }
  return true;
}

planning::ObjectPlan PlanFittedObject(const model::Scene& fitted, const model::Scene& tested, int t,
                                      const planning::GraspScene& scene,
                                      const hand::HandModel& hand,
                                      const planning::PlannerOptions& options,
                                      const CloudPlanOptions& cs, const MeshCache* cache,
                                      const ProgressCallback& progress) {
  // The keys left out apply to the plan's own order too (its weight key).
  planning::PlannerOptions keyed = options;
  if (cs.ranking == "robust") keyed.ranking = planning::RankingKeysWithout(cs.ranking_without);
  planning::ObjectPlan plan = PlanOne(fitted.objects.at(t), scene, hand, keyed, progress);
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
                                on_primitives ? "reconstructed" : "primitives", keyed, &plan,
                                same ? std::nullopt : std::make_optional(std::move(bare)));
  }
  return plan;
}

CloudPlan PlanCloud(const std::string& path, const hand::HandModel& hand, const PlanOptions& s,
                    const CloudPlanOptions& cs) {
  CloudRun run = MakeCloudRun(s, cs);
  perception::SceneFitResult fit = perception::FitSceneFile(path, run.fit);
  return PlanFit(std::move(fit), path, hand, s, cs, std::move(run));
}

CloudPlan PlanCloud(const perception::PointCloud& cloud, const hand::HandModel& hand,
                    const PlanOptions& s, const CloudPlanOptions& cs,
                    const std::optional<Eigen::Isometry3d>& X_WC, const std::string& source) {
  CloudRun run = MakeCloudRun(s, cs);
  if (X_WC) {
    if (!X_WC->matrix().allFinite()) {
      throw std::invalid_argument(source + ": X_WC: the sensor pose must be finite");
    }
    // The points stay in W; the fit needs only where the sensor was (up comes from the data).
    run.fit.sensor_C = X_WC->translation();
  }
  perception::SceneFitResult fit = perception::FitCloud(cloud, run.fit);
  fit.scene.source_path = source;
  return PlanFit(std::move(fit), source, hand, s, cs, std::move(run));
}

}  // namespace pipeline
