#include "app/plan_cloud.h"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "app/cloud_pictures.h"
#include "app/pictures.h"
#include "model/atomic_file.h"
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
  perception::ObstacleMapOptions map_options;
  map_options.resolution = cs.octree_resolution;
  map_options.max_range = cs.cloud.max_range;
  map_options.unknown_occupied = cs.unknown == "occupied";
  std::string error;
  if (!map_options.IsValid(&error)) throw std::invalid_argument("--octree-resolution: " + error);

  perception::SceneFitResult fit = perception::FitSceneFile(path, MakeFitOptions(cs.cloud, s.seed));
  std::cout << fit.message << "\n";
  if (fit.scene.objects.empty()) {
    throw std::runtime_error(path + ": no graspable object found (" + fit.clusters.message + ")");
  }
  const std::vector<int> targets = SelectTargets(fit.scene, path, s.object);
  if (s.support) options.generation.support = SupportOf(fit.scene);
  fs::create_directories(s.out_dir);

  // The meshes first (scene.yaml names them), then the scene.
  for (size_t i = 0; i < fit.objects.size(); ++i) {
    const std::string mesh_path = (fs::absolute(s.out_dir) / (fit.scene.objects[i].name + ".ply"))
                                      .lexically_normal()
                                      .string();
    model::WriteFileAtomically(
        mesh_path, [&](std::ostream& out) { model::WritePly(out, fit.objects[i].mesh.mesh_C); },
        true);
    fit.scene.objects[i].mesh_path = mesh_path;
  }
  const std::string scene_path = (fs::path(s.out_dir) / "scene.yaml").string();
  model::WriteScene(fit.scene, scene_path);

  std::vector<planning::ObjectPlan> plans;
  std::vector<planning::GraspScene> grasp_scenes;
  double seconds_maps = 0;
  model::Scene tested = fit.scene;
  if (cs.object_mesh == "primitives") {
    for (auto& o : tested.objects) o.mesh_path.clear();
  }
  for (int t : targets) {
    planning::GraspScene gs = MakeGraspScene(tested, tested.objects[t]);
    perception::ObstacleMapOptions o = map_options;
    Eigen::AlignedBox3d roi = gs.object_W.Bounds();
    roi.min().array() -= cs.roi_margin;
    roi.max().array() += cs.roi_margin;
    o.roi_C = roi;
    const auto t0 = std::chrono::steady_clock::now();
    perception::ObstacleMapResult map =
        perception::BuildObstacleMap(fit.cloud, perception::ObstacleLabels(fit, t), o);
    seconds_maps += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << fit.scene.objects[t].name << " obstacles: " << map.message << "\n";
    gs.obstacle_voxels_W = std::move(map.voxels_C);
    if (targets.size() == 1) map.map.WriteBt((fs::path(s.out_dir) / "obstacles.bt").string());
    grasp_scenes.push_back(std::move(gs));
    plans.push_back(PlanOne(fit.scene.objects[t], grasp_scenes.back(), hand, options));
    if (cs.ranking == "robust") {
      // The same grasps on the object's other model (its primitives if the plan touched the
      // reconstructed mesh, and the other way round), made of the slipperiest material; the same
      // obstacles.
      model::Scene other = tested;
      const bool on_primitives = cs.object_mesh == "primitives";
      other.objects[t].mesh_path = on_primitives ? fit.scene.objects[t].mesh_path : "";
      other.objects[t].material = SlipperiestMaterial(hand);
      planning::GraspScene check = MakeGraspScene(other, other.objects[t]);
      check.obstacle_voxels_W = grasp_scenes.back().obstacle_voxels_W;
      planning::CrossCheckAndRank(hand, std::move(check),
                                  on_primitives ? "reconstructed" : "primitives", options,
                                  &plans.back());
    }
  }
  if (targets.size() > 1) {
    // One file for all: the map of everything that is not an object.
    perception::BuildObstacleMap(fit.cloud, perception::ObstacleLabels(fit, -1), map_options)
        .map.WriteBt((fs::path(s.out_dir) / "obstacles.bt").string());
  }
  std::cout << std::fixed << std::setprecision(3) << "\nfit "
            << fit.seconds_load + fit.seconds_clean + fit.seconds_support + fit.seconds_cluster +
                   fit.seconds_fit
            << " s, meshes " << fit.seconds_mesh << " s, octrees " << seconds_maps << " s\n\n"
            << std::defaultfloat;
  PrintPlans(plans, s.top);
  std::cout << "\nwrote " << WriteGraspsFile(fit.scene, path, s, plans, hand) << "\n";
  std::cout << "wrote " << scene_path << ", " << (fs::path(s.out_dir) / "obstacles.bt").string()
            << " and the object meshes\n";
  if (s.pictures) {
    const CloudView view = ViewOf(fit);
    const std::string fit_png = (fs::path(s.out_dir) / "fit.png").string();
    WriteFitPicture(view, fit.scene, fit_png);
    std::cout << "wrote " << fit_png << "\n";
    for (size_t i = 0; i < plans.size(); ++i) {
      const auto& object = fit.scene.objects[targets[i]];
      const std::string best =
          WriteCloudGraspPictures(view, object, grasp_scenes[i], plans[i], hand, s.top, s.out_dir);
      if (!best.empty()) std::cout << "wrote " << best << "\n";
    }
  }
  return 0;
}

}  // namespace app
