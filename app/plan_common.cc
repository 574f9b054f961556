#include "app/plan_common.h"

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "app/grasps_json.h"
#include "app/pictures.h"
#include "app/progress.h"
#include "arm/arm_model.h"
#include "hand/hand_model.h"
#include "model/atomic_file.h"
#include "planning/arm_reach.h"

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

// The geometry grasps are tested on: the object's true mesh if it has one, else its primitives.
model::TriangleMesh ObjectMesh(const model::SceneObject& object, const MeshCache* cache) {
  if (object.mesh_path.empty()) return model::PrimitivesMesh(object);
  if (cache != nullptr) {
    const auto it = cache->find(object.mesh_path);
    if (it != cache->end()) return it->second;
  }
  return model::ReadPly(object.mesh_path);
}

planning::GraspScene MakeGraspScene(const model::Scene& scene, const model::SceneObject& target,
                                    const MeshCache* cache) {
  planning::GraspScene gs;
  gs.object_W = ObjectMesh(target, cache);
  if (gs.object_W.empty()) {
    throw std::runtime_error(scene.source_path + ": object '" + target.name + "' has no geometry");
  }
  gs.object_material = target.material;
  gs.center_W = model::CenterOfMass(target);
  gs.torque_scale = 0;
  for (const auto& v : gs.object_W.vertices) {
    gs.torque_scale = std::max(gs.torque_scale, (v - gs.center_W).norm());
  }
  for (const auto& o : scene.objects) {
    if (o.name != target.name) gs.obstacles_W.push_back(ObjectMesh(o, cache));
  }
  for (const auto& o : scene.obstacles) gs.obstacles_W.push_back(ObjectMesh(o, cache));
  if (scene.arm) {
    arm::ArmModel puma = [&] {
      try {
        return arm::ArmModel::Load(arm::BundledArmDir(scene.arm->model));
      } catch (const std::exception& e) {
        throw std::runtime_error(scene.source_path + ": arm.model: " + e.what());
      }
    }();
    // The arm's links must miss every object (the target too) and obstacle: their primitives
    // as solids, and the meshes of entries that have no primitives.
    std::vector<model::Primitive> solids;
    std::vector<model::TriangleMesh> meshes;
    for (const auto* list : {&scene.objects, &scene.obstacles}) {
      for (const auto& e : *list) {
        solids.insert(solids.end(), e.primitives.begin(), e.primitives.end());
        if (e.primitives.empty()) meshes.push_back(ObjectMesh(e, cache));
      }
    }
    gs.arm = std::make_shared<planning::ArmReachChecker>(std::make_shared<planning::ArmReach>(
        std::move(puma), scene.arm->X_WB, scene.arm->X_FH, meshes, solids));
  }
  return gs;
}

std::optional<planning::SupportPlane> SupportOf(const model::Scene& scene) {
  for (const auto& o : scene.obstacles) {
    if (o.name != "table" || o.primitives.size() != 1) continue;
    const auto* box = std::get_if<model::Box>(&o.primitives[0].shape);
    if (!box) continue;
    const Eigen::Isometry3d& X_WT = o.primitives[0].X_WP;
    int k = 0;
    box->size().minCoeff(&k);
    Eigen::Vector3d n = X_WT.linear().col(k);
    // Up is toward the objects (their centres of mass on average).
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& object : scene.objects) centre += model::CenterOfMass(object);
    if (!scene.objects.empty()) centre /= static_cast<double>(scene.objects.size());
    if ((centre - X_WT.translation()).dot(n) < 0) n = -n;
    planning::SupportPlane s;
    s.nhat_W = n.normalized();
    s.p_W = X_WT.translation() + box->size()[k] / 2 * s.nhat_W;
    return s;
  }
  return std::nullopt;
}

hand::HandModel LoadHand(const std::string& dir, const std::string& link_material) {
  hand::HandModel hand = hand::HandModel::Load(dir.empty() ? hand::BundledHandDir() : dir);
  if (!link_material.empty()) hand.SetLinkMaterial(link_material);
  return hand;
}

void AddPlanSettings(CLI::App* sub, PlanSettings* s) {
  sub->add_option("--object", s->object, "Plan this object only (default: all)");
  sub->add_option("--hand", s->hand_dir, "Hand folder (default: the bundled Barrett hand)");
  sub->add_option("--density", s->density, "Sampling density: coarse, default or fine")
      ->check(CLI::IsMember({"coarse", "default", "fine"}));
  sub->add_option("--parallel-planes", s->parallel_planes, "Override: parallel planes (odd)");
  sub->add_option("--divisions", s->divisions, "Override: divisions of 360 degrees");
  sub->add_option("--rotations", s->rotations, "Override: grasp rotations (not a multiple of 3)");
  sub->add_option("--flips", s->flips, "Override: 180-degree rotations (1 or 2)");
  sub->add_option("--hand-material", s->hand_material,
                  "Material of the finger links, e.g. rubber (default: the hand file's)");
  sub->add_option("--threads", s->threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", s->seed, "Random seed (recorded in grasps.json)");
  sub->add_option("--top", s->top, "Best grasps listed and drawn per object")
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", s->out_dir, "Output folder (created if missing)")->required();
  sub->add_flag("--reproducible", s->reproducible,
                "Write timings as 0 so that grasps.json is byte-identical across runs");
  sub->add_flag("!--no-pictures", s->pictures, "Do not render the PNG pictures");
  sub->add_flag("!--no-volume", s->volume,
                "Skip the 6-D wrench-hull volume (most of the plan's time); grasps.json then has "
                "volume 0 and ties in epsilon keep generation order");
  sub->add_flag("!--no-support", s->support,
                "Only the paper's rules, even when the scene has a table (no support rules)");
}

planning::PlannerOptions MakePlannerOptions(const PlanSettings& s) {
  planning::PlannerOptions options;
  options.generation.density = planning::ParseDensity(s.density);
  if (s.parallel_planes) options.generation.parallel_planes = s.parallel_planes;
  if (s.divisions) options.generation.divisions = s.divisions;
  if (s.rotations) options.generation.rotations = s.rotations;
  if (s.flips) options.generation.flips = s.flips;
  options.tester.compute_volume = s.volume;
  options.threads = s.threads > 0 ? s.threads : std::max(1u, std::thread::hardware_concurrency());
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  return options;
}

std::vector<int> SelectTargets(const model::Scene& scene, const std::string& source,
                               const std::string& object) {
  std::vector<int> targets;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (object == "all" || scene.objects[i].name == object) targets.push_back(static_cast<int>(i));
  }
  if (targets.empty()) {
    std::string known;
    for (const auto& o : scene.objects) known += (known.empty() ? "" : ", ") + o.name;
    throw std::invalid_argument(source + ": no object named '" + object +
                                "' (objects: " + (known.empty() ? "none" : known) + ")");
  }
  return targets;
}

planning::ObjectPlan PlanOne(const model::SceneObject& object, const planning::GraspScene& scene,
                             const hand::HandModel& hand, const planning::PlannerOptions& options) {
  Progress progress("planning " + object.name);
  return planning::PlanObject(object.name, object.primitives, hand, scene, options,
                              [&](int d, int n) { progress(d, n); });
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
  GraspsFileInfo info;
  info.source = source;
  info.hand = hand.name();
  info.frame = scene.frame;
  info.seed = s.seed;
  info.reproducible = s.reproducible;
  info.arm = scene.arm;
  const std::string json_path = (std::filesystem::path(s.out_dir) / "grasps.json").string();
  const std::string text = GraspsJson(info, plans, hand).dump(1) + "\n";
  model::WriteFileAtomically(json_path, [&](std::ostream& out) { out << text; });
  return json_path;
}

int PlanScene(const model::Scene& scene, const std::string& source, const PlanSettings& s) {
  const hand::HandModel hand = LoadHand(s.hand_dir, s.hand_material);
  planning::PlannerOptions options = MakePlannerOptions(s);
  if (s.support) options.generation.support = SupportOf(scene);
  const std::vector<int> targets = SelectTargets(scene, source, s.object);
  std::filesystem::create_directories(s.out_dir);

  std::vector<planning::ObjectPlan> plans;
  std::vector<planning::GraspScene> grasp_scenes;
  for (int t : targets) {
    grasp_scenes.push_back(MakeGraspScene(scene, scene.objects[t]));
    plans.push_back(PlanOne(scene.objects[t], grasp_scenes.back(), hand, options));
  }
  PrintPlans(plans, s.top);
  std::cout << "\nwrote " << WriteGraspsFile(scene, source, s, plans, hand) << "\n";
  if (s.pictures) {
    for (size_t i = 0; i < plans.size(); ++i) {
      for (const auto& path : WritePlanPictures(scene.objects[targets[i]], grasp_scenes[i],
                                                plans[i], hand, s.top, s.out_dir)) {
        std::cout << "wrote " << path << "\n";
      }
    }
  }
  return 0;
}

}  // namespace app
