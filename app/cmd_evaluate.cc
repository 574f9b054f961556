// `primgrasp evaluate GRASPS.json --model MODEL.yaml`: re-executes planned grasps in another scene
// (e.g. the true shapes of a synthetic scene) and says what each one closed on.

#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

#include "app/commands.h"
#include "app/json_read.h"
#include "app/plan_common.h"
#include "model/parallel_for.h"
#include "model/scene.h"
#include "planning/grasp_tester.h"

namespace app {
namespace {

struct EvaluateArgs {
  std::string grasps_path;
  std::string model_path;
  std::string hand_dir;
  std::string hand_material;
  int threads = 0;
  bool json = false;
};

struct ListedGrasp {
  int rank = 0;
  planning::GraspCandidate candidate;
};

struct ListedObject {
  std::string name;
  std::vector<ListedGrasp> grasps;
};

struct GraspsFile {
  std::string frame;
  std::string hand;
  std::vector<ListedObject> objects;
};

// The parts of grasps.json that re-executing a grasp needs (docs/grasps_format.md). Other fields
// are ignored: later versions may add some.
GraspsFile ReadGraspsFile(const std::string& path) {
  const nlohmann::json doc = ReadJsonFile(path);
  if (!doc.is_object()) Bad(path, "(top level)", "expected an object; got " + Shown(doc));
  const std::string format = String(Required(doc, "format", path, "format"), path, "format");
  if (format != "primgrasp-grasps-1") {
    Bad(path, "format", "expected \"primgrasp-grasps-1\"; got " + Shown(doc.at("format")));
  }
  GraspsFile f;
  f.frame = doc.contains("frame") ? String(doc.at("frame"), path, "frame") : "world";
  f.hand = String(Required(doc, "hand", path, "hand"), path, "hand");
  const nlohmann::json& objects = Required(doc, "objects", path, "objects");
  if (!objects.is_array()) Bad(path, "objects", "expected an array; got " + Shown(objects));
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string at = "objects[" + std::to_string(i) + "]";
    ListedObject o;
    o.name = String(Required(objects[i], "name", path, at + ".name"), path, at + ".name");
    const nlohmann::json& grasps = Required(objects[i], "grasps", path, at + ".grasps");
    if (!grasps.is_array()) Bad(path, at + ".grasps", "expected an array; got " + Shown(grasps));
    for (size_t k = 0; k < grasps.size(); ++k) {
      const std::string g = at + ".grasps[" + std::to_string(k) + "]";
      const nlohmann::json& j = grasps[k];
      ListedGrasp lg;
      const double rank = Number(Required(j, "rank", path, g + ".rank"), path, g + ".rank");
      if (rank < 1 || rank != static_cast<int>(rank)) {
        Bad(path, g + ".rank", "expected a whole number >= 1; got " + Shown(j.at("rank")));
      }
      lg.rank = static_cast<int>(rank);
      lg.candidate.preshape =
          String(Required(j, "preshape", path, g + ".preshape"), path, g + ".preshape");
      if (j.contains("primitive"))
        lg.candidate.primitive = String(j.at("primitive"), path, g + ".primitive");
      if (j.contains("rule")) lg.candidate.rule = String(j.at("rule"), path, g + ".rule");
      lg.candidate.X_WH_start =
          Pose(Required(j, "start_pose", path, g + ".start_pose"), path, g + ".start_pose");
      o.grasps.push_back(lg);
    }
    f.objects.push_back(std::move(o));
  }
  return f;
}

struct Verdict {
  std::optional<std::string> closed_on;  ///< The object the hand closed on; none: nullopt.
  std::string outcome = "no_contact";    ///< The tester's outcome on that object (or the first).
  bool force_closure = false;
  double epsilon = 0;
  int contacts = 0;
};

int RunEvaluate(const EvaluateArgs& args) {
  const GraspsFile file = ReadGraspsFile(args.grasps_path);
  const model::Scene scene = model::LoadScene(args.model_path);
  if (file.frame != scene.frame) {
    throw std::runtime_error(args.grasps_path + ": frame: the grasps are in frame '" + file.frame +
                             "' but " + args.model_path + " is in frame '" + scene.frame + "'");
  }
  if (scene.objects.empty()) throw std::runtime_error(args.model_path + ": objects: none to grasp");
  const hand::HandModel hand = LoadHand(args.hand_dir, args.hand_material);
  if (file.hand != hand.name()) {
    throw std::runtime_error(args.grasps_path + ": hand: the grasps are for '" + file.hand +
                             "' but the hand loaded is '" + hand.name() + "' (use --hand)");
  }
  for (const auto& o : file.objects) {
    for (const auto& g : o.grasps) {
      if (!hand.preshapes().count(g.candidate.preshape)) {
        throw std::runtime_error(args.grasps_path + ": objects '" + o.name + "' rank " +
                                 std::to_string(g.rank) + ": preshape: '" + g.candidate.preshape +
                                 "' is not a preshape of " + hand.name());
      }
    }
  }
  // One tester per object of the scene: that object to touch, everything else an obstacle.
  std::vector<std::unique_ptr<planning::GraspTester>> testers;
  for (const auto& o : scene.objects) {
    testers.push_back(std::make_unique<planning::GraspTester>(hand, MakeGraspScene(scene, o),
                                                              planning::TesterOptions{}));
  }
  std::vector<const ListedGrasp*> all;
  for (const auto& o : file.objects) {
    for (const auto& g : o.grasps) all.push_back(&g);
  }
  // A grasp closes on the object whose run touches it with the fewest back-offs (the others' runs
  // back off from it as from an obstacle), then the most contacts, then the first in the file.
  std::vector<Verdict> verdicts(all.size());
  const int threads =
      args.threads > 0 ? args.threads : static_cast<int>(std::thread::hardware_concurrency());
  model::ParallelFor(static_cast<int>(all.size()), threads, [&](int i) {
    Verdict v;
    int best = -1;
    planning::GraspResult best_r;
    for (size_t k = 0; k < testers.size(); ++k) {
      planning::GraspResult r = testers[k]->Test(all[i]->candidate);
      if (k == 0) v.outcome = planning::OutcomeName(r.outcome);
      if (r.outcome != planning::Outcome::kEvaluated) continue;
      if (best < 0 || r.backoffs < best_r.backoffs ||
          (r.backoffs == best_r.backoffs && r.contacts.size() > best_r.contacts.size())) {
        best = static_cast<int>(k);
        best_r = std::move(r);
      }
    }
    if (best >= 0) {
      v.closed_on = scene.objects[best].name;
      v.outcome = planning::OutcomeName(best_r.outcome);
      v.force_closure = best_r.quality.force_closure;
      v.epsilon = best_r.quality.epsilon;
      v.contacts = static_cast<int>(best_r.contacts.size());
    }
    verdicts[i] = v;
  });

  size_t i = 0;
  if (args.json) {
    nlohmann::ordered_json root;
    root["objects"] = nlohmann::ordered_json::array();
    for (const auto& o : file.objects) {
      nlohmann::ordered_json jo;
      jo["name"] = o.name;
      jo["grasps"] = nlohmann::ordered_json::array();
      for (const auto& g : o.grasps) {
        const Verdict& v = verdicts[i++];
        nlohmann::ordered_json jg;
        jg["rank"] = g.rank;
        jg["closed_on"] = v.closed_on ? nlohmann::ordered_json(*v.closed_on) : nullptr;
        jg["force_closure"] = v.force_closure;
        jg["epsilon"] = v.epsilon;
        jg["outcome"] = v.outcome;
        jg["contacts"] = v.contacts;
        jo["grasps"].push_back(jg);
      }
      root["objects"].push_back(jo);
    }
    std::cout << root.dump() << "\n";
    return 0;
  }
  std::cout << "grasps of " << args.grasps_path << " executed in " << args.model_path << "\n";
  for (const auto& o : file.objects) {
    int closure = 0;
    std::cout << "\n" << o.name << ":\n";
    std::cout << std::setw(6) << "rank"
              << "  " << std::left << std::setw(16) << "closed on" << std::setw(20) << "outcome"
              << std::right << std::setw(10) << "epsilon" << std::setw(10) << "contacts"
              << "\n";
    for (const auto& g : o.grasps) {
      const Verdict& v = verdicts[i++];
      closure += v.force_closure ? 1 : 0;
      std::cout << std::setw(6) << g.rank << "  " << std::left << std::setw(16)
                << v.closed_on.value_or("-") << std::setw(20) << v.outcome << std::right
                << std::setw(10) << std::fixed << std::setprecision(4) << v.epsilon << std::setw(10)
                << v.contacts << "\n";
    }
    std::cout << "  " << closure << " of " << o.grasps.size() << " grasps have force closure\n";
  }
  return 0;
}

}  // namespace

void AddEvaluateCommand(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<EvaluateArgs>();
  auto* sub = app.add_subcommand(
      "evaluate",
      "Re-execute every grasp of a grasps.json (from its start pose and preshape) in another "
      "scene, e.g. the true shapes of a synthetic scene, and report what each closed on, force "
      "closure and epsilon.");
  sub->add_option("grasps", args->grasps_path, "grasps.json written by `primgrasp plan`")
      ->required();
  sub->add_option("--model", args->model_path,
                  "Scene to execute them in (YAML, docs/model_format.md), in the grasps' frame")
      ->required();
  sub->add_option("--hand", args->hand_dir, "Hand folder (default: the bundled Barrett hand)");
  sub->add_option("--hand-material", args->hand_material,
                  "Material of the finger links, e.g. rubber (default: the hand file's)");
  sub->add_option("--threads", args->threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--json", args->json,
                "Print {\"objects\": [{\"name\", \"grasps\": [{\"rank\", \"closed_on\", "
                "\"force_closure\", \"epsilon\", \"outcome\", \"contacts\"}]}]}");
  sub->callback([args, runner] { *runner = [args] { return RunEvaluate(*args); }; });
}

}  // namespace app
