#include "app/plan_cloud.h"

#include <filesystem>
#include <future>
#include <iomanip>
#include <iostream>
#include <stdexcept>
#include <string>

#include "app/cloud_common.h"
#include "app/cloud_pictures.h"
#include "app/pictures.h"
#include "app/view_page.h"
#include "model/parallel_for.h"
#include "pipeline/plan_files.h"
#include "planning/planner.h"
#include "planning/ranking_keys.h"

namespace app {
namespace {

namespace fs = std::filesystem;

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

void AddCloudPlanSettings(CLI::App* sub, pipeline::CloudPlanOptions* s) {
  AddCloudSettings(sub, &s->cloud);
  sub->add_option("--octree-resolution", s->octree_resolution,
                  "Edge of the obstacle octree's voxels (m), for clouds")
      ->check(CLI::Range(pipeline::kMinOctreeResolution, pipeline::kMaxOctreeResolution))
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
  sub->add_option(
         "--ranking-without", s->ranking_without,
         "For clouds, with --ranking robust: leave these keys of the ranking out, e.g. "
         "critical,shifted (check, weight, bare, clear, critical, epsilon, friction, shifted; "
         "docs/planner.md), to measure what each earns")
      // Checked when parsed, as the other options' values are, so that a wrong key is refused
      // for a model too (where the cloud options do not apply).
      ->check(CLI::Validator(
          [](std::string& text) {
            try {
              planning::RankingKeysWithout(text);
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
            return std::string();
          },
          "KEY,..."));
}

std::vector<std::string> WriteCloudPlanPictures(const pipeline::CloudPlan& result,
                                                const hand::HandModel& hand, const PlanSettings& s,
                                                const std::string& dir) {
  const perception::SceneFitResult& fit = result.fit;
  const std::vector<planning::ObjectPlan>& plans = result.plans;
  const int threads = pipeline::MakePlannerOptions(s.plan).threads;
  const CloudView view = ViewOf(fit);
  const std::string fit_png = (fs::path(dir) / "fit.png").string();
  // The fit's picture and each object's, side by side on the threads (each its own file).
  std::vector<std::string> written(plans.size() + 1);
  model::ParallelFor(static_cast<int>(written.size()), threads, [&](int i) {
    if (i == 0) {
      WriteFitPicture(view, fit.scene, fit_png);
      written[0] = fit_png;
      return;
    }
    written[i] =
        WriteCloudGraspPictures(view, fit.scene.objects[result.targets[i - 1]],
                                result.grasp_scenes[i - 1], plans[i - 1], hand, s.top, dir);
  });
  std::vector<std::string> paths;
  for (const auto& w : written) {
    if (!w.empty()) paths.push_back(w);
  }
  return paths;
}

int RunPlanCloud(const std::string& path, const PlanSettings& s,
                 const pipeline::CloudPlanOptions& cloud_settings) {
  const hand::HandModel hand = pipeline::LoadHand(s.hand_dir, s.hand_material);
  pipeline::CloudPlanOptions cs = cloud_settings;
  cs.mesh_dir = s.out_dir;
  cs.message = [](const std::string& line) { std::cout << line << "\n"; };
  const pipeline::CloudPlan result = pipeline::PlanCloud(path, hand, WithProgressBar(s), cs);
  const perception::SceneFitResult& fit = result.fit;
  const pipeline::SceneObstacles& obstacles = result.obstacles;
  const std::vector<std::string> files =
      pipeline::WriteCloudPlanFiles(result, hand, {path, s.plan.seed, s.reproducible}, s.out_dir);
  std::cout << std::fixed << std::setprecision(3) << "\nfit "
            << fit.seconds_load + fit.seconds_clean + fit.seconds_support + fit.seconds_cluster +
                   fit.seconds_fit
            << " s, meshes " << fit.seconds_mesh << " s, obstacles " << result.seconds_obstacles
            << " s (tasks side by side: octrees " << obstacles.seconds_octrees
            << " s, collision trees " << obstacles.seconds_meshes << " s)\n\n"
            << std::defaultfloat;
  PrintPlans(result.plans, s.top);
  std::cout << "\nwrote " << files[2] << "\n";
  std::cout << "wrote " << files[0] << ", " << files[1] << " and the object meshes\n";
  // The browser view reads back the files written above, so with more than one thread it is
  // written beside the pictures; the lines keep their order.
  pipeline::ViewOptions view;
  view.cloud_path = path;
  view.units = cs.cloud.units;
  view.max_points = s.view_points;
  const bool beside = s.view && s.pictures && pipeline::MakePlannerOptions(s.plan).threads > 1;
  std::future<std::string> view_line;
  if (beside) {
    view_line = std::async(std::launch::async,
                           [&s, &hand, view] { return WriteViewPage(s.out_dir, hand, view); });
  }
  if (s.pictures) {
    for (const auto& w : WriteCloudPlanPictures(result, hand, s, s.out_dir)) {
      std::cout << "wrote " << w << "\n";
    }
  }
  if (s.view) {
    const std::string line = beside ? view_line.get() : WriteViewPage(s.out_dir, hand, view);
    std::cout << "wrote " << line << "\n";
  }
  return 0;
}

}  // namespace app
