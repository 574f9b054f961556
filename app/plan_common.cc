#include "app/plan_common.h"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/hand_options.h"
#include "app/pictures.h"
#include "app/progress.h"
#include "app/view_page.h"
#include "hand/hand_model.h"
#include "pipeline/plan_files.h"
#include "pipeline/plan_scene.h"

namespace app {
namespace {

std::string Seconds(double s) {
  std::ostringstream os;
  os << std::fixed;
  if (s >= 10)
    os << std::setprecision(1) << s << " s";
  else if (s >= 0.1)
    os << std::setprecision(2) << s << " s";
  else
    os << std::setprecision(1) << s * 1e3 << " ms";
  return os.str();
}

}  // namespace

void AddPlanSettings(CLI::App* sub, PlanSettings* s) {
  sub->add_option("--object", s->plan.object, "Plan this object only (default: all)");
  AddHandOption(sub, &s->hand_dir);
  sub->add_option("--density", s->plan.density, "Sampling density: coarse, default or fine")
      ->check(CLI::IsMember({"coarse", "default", "fine"}));
  sub->add_option("--parallel-planes", s->plan.parallel_planes, "Override: parallel planes (odd)");
  sub->add_option("--divisions", s->plan.divisions, "Override: divisions of 360 degrees");
  sub->add_option("--rotations", s->plan.rotations,
                  "Override: grasp rotations (not a multiple of 3)");
  sub->add_option("--flips", s->plan.flips, "Override: 180-degree rotations (1 or 2)");
  AddHandMaterialOption(sub, &s->hand_material);
  sub->add_option("--threads", s->plan.threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", s->plan.seed, "Random seed (recorded in grasps.json)");
  sub->add_option("--top", s->top, "Best grasps listed and drawn per object")
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", s->out_dir, "Output folder (created if missing)")->required();
  sub->add_flag("--reproducible", s->reproducible,
                "Write timings as 0 so that grasps.json is byte-identical across runs");
  sub->add_flag("!--no-pictures", s->pictures, "Do not render the PNG pictures");
  sub->add_flag("!--no-view", s->view, "Do not write view.html, the browser view");
  sub->add_option("--view-points", s->view_points, "Most cloud points view.html draws")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("!--no-volume", s->plan.volume,
                "Skip the 6-D wrench-hull volume and lift (most of the plan's time); grasps.json "
                "then has volume and lift 0 and ties in epsilon keep generation order");
  sub->add_option("--object-density", s->plan.object_density,
                  "The objects' density (kg/m^3) for their weight: with a parallel jaw, the "
                  "grasps that hold it (grasps.json holds_weight) rank first; 0: no weight")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_flag("!--no-support", s->plan.support,
                "Only the paper's rules, even when the scene has a table (no support rules)");
}

pipeline::PlanOptions WithProgressBar(const PlanSettings& s) {
  pipeline::PlanOptions o = s.plan;
  auto bar = std::make_shared<Progress>("");
  o.progress = [bar](const std::string& label, int done, int total) {
    bar->Draw(label, done, total);
  };
  return o;
}

void PrintPlans(const std::vector<planning::ObjectPlan>& plans, int top) {
  // The paper's Table I.
  std::cout << std::left << std::setw(14) << "object" << std::right << std::setw(8) << "tested"
            << std::setw(11) << "F-C found" << std::setw(11) << "time" << std::setw(14)
            << "time / F-C"
            << "\n";
  for (const auto& p : plans) {
    std::cout << std::left << std::setw(14) << p.object << std::right << std::setw(8)
              << p.stats.tested << std::setw(11) << p.stats.force_closure << std::setw(11)
              << Seconds(p.stats.seconds) << std::setw(14)
              << (p.stats.force_closure > 0 ? Seconds(p.stats.seconds / p.stats.force_closure)
                                            : "-")
              << "\n";
  }
  for (const auto& p : plans) {
    if (!p.graspable) {
      std::cout << "\n" << p.object << ": not graspable: " << p.reason << "\n";
      continue;
    }
    std::cout << "\n"
              << p.object << ": best " << std::min<int>(top, p.ranked.size()) << " of "
              << p.ranked.size() << " evaluated grasps\n";
    for (int i = 0; i < std::min<int>(top, p.ranked.size()); ++i) {
      const auto& g = p.ranked[i];
      std::cout << "  " << i + 1 << ". epsilon " << std::fixed << std::setprecision(4)
                << g.quality.epsilon << "  volume " << std::scientific << std::setprecision(2)
                << g.quality.volume << std::defaultfloat << "  " << g.candidate.rule << " on "
                << g.candidate.primitive << " (" << g.candidate.preshape << "), "
                << g.contacts.size() << " contacts";
      if (i < static_cast<int>(p.checks.size()) && p.checks[i].tested) {
        std::cout << "; on the " << p.checked_on << " " << std::fixed << std::setprecision(4)
                  << p.checks[i].quality.epsilon << std::defaultfloat;
      }
      std::cout << "\n";
    }
  }
}

std::string WriteGraspsFile(const model::Scene& scene, const std::string& source,
                            const PlanSettings& s, const std::vector<planning::ObjectPlan>& plans,
                            const hand::HandModel& hand) {
  return pipeline::WriteGraspsJson(scene, plans, hand, {source, s.plan.seed, s.reproducible},
                                   s.out_dir);
}

std::vector<std::string> WriteScenePlanPictures(const model::Scene& scene,
                                                const pipeline::ScenePlan& plan,
                                                const hand::HandModel& hand, const PlanSettings& s,
                                                const std::string& dir) {
  std::vector<std::string> paths;
  for (size_t i = 0; i < plan.plans.size(); ++i) {
    for (auto& path : WritePlanPictures(scene.objects[plan.targets[i]], plan.grasp_scenes[i],
                                        plan.plans[i], hand, s.top, dir)) {
      paths.push_back(std::move(path));
    }
  }
  return paths;
}

int RunPlanScene(const model::Scene& scene, const std::string& source, const PlanSettings& s) {
  const hand::HandModel hand = pipeline::LoadHand(s.hand_dir, s.hand_material);
  const pipeline::ScenePlan result = pipeline::PlanScene(scene, source, hand, WithProgressBar(s));
  std::filesystem::create_directories(s.out_dir);
  const std::vector<planning::ObjectPlan>& plans = result.plans;
  PrintPlans(plans, s.top);
  std::cout << "\nwrote " << WriteGraspsFile(scene, source, s, plans, hand) << "\n";
  if (s.pictures) {
    for (const auto& path : WriteScenePlanPictures(scene, result, hand, s, s.out_dir)) {
      std::cout << "wrote " << path << "\n";
    }
  }
  if (s.view) {
    pipeline::ViewOptions view;
    view.model_path = source;
    view.max_points = s.view_points;
    const std::string line = WriteViewPage(s.out_dir, hand, view);
    std::cout << "wrote " << line << "\n";
  }
  return 0;
}

}  // namespace app
