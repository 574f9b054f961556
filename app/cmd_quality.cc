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
#include "pipeline/json_read.h"
#include "planning/quality.h"

namespace app {
namespace internal {
namespace {

using pipeline::Bad;
using pipeline::CheckKeys;
using pipeline::Number;
using pipeline::ReadJsonFile;
using pipeline::Required;
using pipeline::Shown;
using pipeline::Vector3;

struct QualityCliOptions {
  std::string path;
  int edges = planning::QualityOptions{}.edges;
  bool json = false;
  bool no_volume = false;
  bool reference = false;
};

struct QualityInput {
  std::vector<planning::Contact> contacts;
  std::optional<Eigen::Vector3d> center;
  std::optional<double> torque_scale;
};

QualityInput ReadContacts(const std::string& path) {
  const nlohmann::json doc = ReadJsonFile(path);
  if (!doc.is_object()) {
    Bad(path, "(top level)",
        "expected an object with \"contacts\"; got " + Shown(doc));
  }
  CheckKeys(doc, {"contacts", "center", "torque_scale"}, path, "");
  const nlohmann::json& list = Required(doc, "contacts", path, "contacts");
  if (!list.is_array()) {
    Bad(path, "contacts", "expected an array of contacts; got " + Shown(list));
  }
  QualityInput input;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = "contacts[" + std::to_string(i) + "]";
    const nlohmann::json& c = list[i];
    if (!c.is_object()) {
      Bad(path, at,
          "expected an object with position, normal, friction; got " +
              Shown(c));
    }
    CheckKeys(c, {"position", "normal", "friction"}, path, at + ".");
    planning::Contact contact;
    contact.p_W = Vector3(Required(c, "position", path, at + ".position"), path,
                          at + ".position");
    contact.nhat_W = Vector3(Required(c, "normal", path, at + ".normal"), path,
                             at + ".normal");
    if (!(contact.nhat_W.norm() > 0)) {
      Bad(path, at + ".normal",
          "must be non-zero; got " + Shown(c.at("normal")));
    }
    contact.friction = Number(Required(c, "friction", path, at + ".friction"),
                              path, at + ".friction");
    if (contact.friction < 0) {
      Bad(path, at + ".friction",
          "expected a number >= 0; got " + Shown(c.at("friction")));
    }
    input.contacts.push_back(contact);
  }
  if (doc.contains("center")) {
    input.center = Vector3(doc.at("center"), path, "center");
  }
  if (doc.contains("torque_scale")) {
    const double rho = Number(doc.at("torque_scale"), path, "torque_scale");
    if (!(rho > 0)) {
      Bad(path, "torque_scale",
          "expected a number > 0 (m); got " + Shown(doc.at("torque_scale")));
    }
    input.torque_scale = rho;
  }
  return input;
}

int RunQuality(const QualityCliOptions& cli) {
  planning::QualityOptions options;
  options.edges = cli.edges;
  options.compute_volume = !cli.no_volume;
  std::string error;
  if (!options.IsValid(&error)) throw std::runtime_error("--edges: " + error);
  const QualityInput input = ReadContacts(cli.path);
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
