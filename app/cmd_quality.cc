// `primgrasp quality CONTACTS.json`: the Ferrari-Canny epsilon and volume of
// one grasp given as contacts (docs/quality.md has the definition and the file
// format).

#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.h"
#include "pipeline/contacts_file.h"
#include "planning/quality.h"

namespace app {
namespace internal {
namespace {

using pipeline::QualityInput;
using pipeline::ReadContactsFile;

struct QualityCliOptions {
  std::string path;
  int edges = planning::QualityOptions{}.edges;
  bool json = false;
  bool no_volume = false;
  bool reference = false;
};

int RunQuality(const QualityCliOptions& cli) {
  planning::QualityOptions options;
  options.edges = cli.edges;
  options.compute_volume = !cli.no_volume;
  std::string error;
  if (!options.IsValid(&error)) throw std::runtime_error("--edges: " + error);
  const QualityInput input = ReadContactsFile(cli.path);
  options.center = input.center;
  options.torque_scale = input.torque_scale;
  const planning::QualityResult r =
      cli.reference
          ? planning::EvaluateQualityReference(input.contacts, options)
          : planning::EvaluateQuality(input.contacts, options);
  if (cli.json) {
    nlohmann::ordered_json out;
    out["force_closure"] = r.force_closure;
    out["epsilon"] = r.epsilon;
    out["volume"] = r.volume;
    out["weakest"] =
        std::vector<double>(r.weakest.data(), r.weakest.data() + 6);
    out["reason"] = r.reason;
    std::cout << out.dump() << "\n";
  } else {
    std::cout << r.ToString();
  }
  return 0;
}

}  // namespace
}  // namespace internal

void AddQualityCommand(CLI::App& app, Runner* runner) {
  auto cli = std::make_shared<internal::QualityCliOptions>();
  auto* sub = app.add_subcommand(
      "quality",
      "Force closure, Ferrari-Canny epsilon, volume and weakest wrench "
      "direction of a grasp given as contacts (docs/quality.md)");
  sub->add_option("contacts", cli->path,
                  "JSON file: {\"contacts\": [{\"position\": [x,y,z], "
                  "\"normal\": [x,y,z] (into the object), \"friction\": mu}], "
                  "\"center\": [x,y,z], \"torque_scale\": rho} (m; center and "
                  "torque_scale optional)")
      ->required();
  sub->add_option("--edges", cli->edges,
                  "friction-cone edges per contact, 3 to 1024")
      ->capture_default_str();
  sub->add_flag("--json", cli->json,
                "print {\"force_closure\", \"epsilon\", \"volume\", "
                "\"weakest\", \"reason\"} as one JSON line");
  sub->add_flag("--no-volume", cli->no_volume,
                "skip the 6-D volume (the costly part); prints volume 0");
  sub->add_flag("--reference", cli->reference,
                "use the plain qhull hull instead of the fast path");
  sub->callback([runner, cli] {
    *runner = [cli] { return internal::RunQuality(*cli); };
  });
}

}  // namespace app
