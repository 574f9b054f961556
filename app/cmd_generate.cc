// `primgrasp generate`: draws a synthetic scene of a kind (sim/scene_generator.h; default a
// tabletop) and writes its cloud (DIR/cloud.pcd) and ground truth (DIR/truth.yaml), both in the
// cloud's own frame.

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "app/commands.h"
#include "model/atomic_file.h"
#include "model/pose.h"
#include "model/scene.h"
#include "sim/pcd_writer.h"
#include "sim/scene_generator.h"

namespace app {
namespace internal {
namespace {

struct GenerateOptions {
  std::string seed = "1";
  std::string objects = "1-4";
  std::string kinds;  // empty: all
  std::string scene = "tabletop";
  bool wide_sizes = false;
  bool no_noise = false;
  bool no_clutter = false;
  std::string out;
};

// A whole decimal number in [0, max] into *value; false otherwise.
bool ParseCount(const std::string& text, long long max, long long* value) {
  if (text.empty() || text.size() > 20) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE || v > static_cast<unsigned long long>(max)) return false;
  *value = static_cast<long long>(v);
  return true;
}

std::vector<std::string> SplitComma(const std::string& text) {
  std::vector<std::string> items;
  for (size_t start = 0;;) {
    const size_t comma = text.find(',', start);
    items.push_back(text.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

std::string Joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string text;
  for (const auto& a : items) text += (text.empty() ? "" : separator) + a;
  return text;
}

// The truth file's comment lines: how it was made and what the frames are.
std::string TruthHeader(uint64_t seed, const sim::GeneratedScene& scene) {
  std::string frame;
  if (scene.scene == "world_frame") {
    frame = "a z-up world frame W (frame: world; the table top level); the sensor pose X_WC " +
            model::ToString(scene.X_FS) +
            (scene.cloud.viewpoint.matrix() == Eigen::Matrix4d::Identity()
                 ? " is not in cloud.pcd (VIEWPOINT identity)"
                 : " is cloud.pcd's VIEWPOINT");
  } else if (scene.scene == "laser") {
    frame = "the laser scanner's own frame S (frame: sensor)";
  } else {
    frame = "the camera's optical frame (x right, y down, z forward)";
  }
  std::string resting;
  for (size_t i = 0; i < scene.resting_on.size(); ++i) {
    if (scene.resting_on[i] != "table" && !scene.resting_on[i].empty()) {
      resting += "\n# " + scene.truth_C.objects[i].name + " rests on " + scene.resting_on[i] +
                 " (its top face)";
    }
  }
  const std::string kinds = Joined(scene.kinds, ", ");
  return "# primgrasp generate --scene " + scene.scene + " --seed " + std::to_string(seed) +
         ": ground truth of cloud.pcd, in " + frame + ".\n" +
         (scene.scene == "no_table"
              ? "# Sensor pose in the object's own frame T (z up, resting on z = 0): X_TC "
              : "# Sensor pose in the table frame T (z up, table top z = 0): X_TC ") +
         model::ToString(scene.X_TC) + "\n# Object kinds: " + (kinds.empty() ? "none" : kinds) +
         resting + "\n";
}

int RunGenerate(const GenerateOptions& o) {
  sim::GeneratorOptions g;
  {
    const auto& all = sim::SceneKinds();
    if (std::find(all.begin(), all.end(), o.scene) == all.end()) {
      throw std::invalid_argument("generate: --scene: unknown scene kind '" + o.scene +
                                  "'; known: " + Joined(all, ","));
    }
    g.scene = o.scene;
    g.wide_sizes = o.wide_sizes;
  }
  // --seed: 0 .. 2^64 - 1.
  uint64_t seed = 0;
  {
    bool ok = !o.seed.empty() && o.seed.size() <= 20;
    for (char c : o.seed) ok = ok && c >= '0' && c <= '9';
    errno = 0;
    if (ok) seed = std::strtoull(o.seed.c_str(), nullptr, 10);
    if (!ok || errno == ERANGE) {
      throw std::invalid_argument("generate: --seed: expected a whole number in [0, 2^64); got '" +
                                  o.seed + "'");
    }
  }
  {
    const size_t dash = o.objects.find('-');
    long long lo = 0, hi = 0;
    const bool ok = dash == std::string::npos
                        ? ParseCount(o.objects, 1000, &lo) && ParseCount(o.objects, 1000, &hi)
                        : ParseCount(o.objects.substr(0, dash), 1000, &lo) &&
                              ParseCount(o.objects.substr(dash + 1), 1000, &hi);
    if (!ok || lo > hi || hi > 6) {
      throw std::invalid_argument(
          "generate: --objects: expected N or MIN-MAX with 0 <= MIN <= MAX <= 6; got '" +
          o.objects + "'");
    }
    g.min_objects = static_cast<int>(lo);
    g.max_objects = static_cast<int>(hi);
  }
  if (!o.kinds.empty()) {
    g.kinds = SplitComma(o.kinds);
    for (const auto& k : g.kinds) {
      const auto& all = sim::ObjectKinds();
      if (std::find(all.begin(), all.end(), k) == all.end()) {
        throw std::invalid_argument("generate: --kinds: unknown kind '" + k + "' in '" + o.kinds +
                                    "'; known: " + Joined(all, ","));
      }
    }
  }
  g.noise.enabled = !o.no_noise;
  g.clutter = !o.no_clutter;
  std::string error;
  if (!g.IsValid(&error)) throw std::invalid_argument("generate: " + error);
  namespace fs = std::filesystem;
  if (o.out.empty()) throw std::invalid_argument("generate: --out: must name a folder; got ''");
  std::error_code ec;
  if (fs::exists(o.out, ec) && !fs::is_directory(o.out, ec)) {
    throw std::invalid_argument("generate: --out: '" + o.out + "' exists and is not a folder");
  }

  const sim::GeneratedScene scene = sim::GenerateScene(g, seed);
  const std::string yaml = TruthHeader(seed, scene) + model::SceneToYaml(scene.truth_C);

  fs::create_directories(o.out, ec);
  if (ec) {
    throw std::runtime_error("generate: --out: cannot create folder '" + o.out +
                             "': " + ec.message());
  }
  const std::string cloud_path = (fs::path(o.out) / "cloud.pcd").string();
  const std::string truth_path = (fs::path(o.out) / "truth.yaml").string();
  sim::WritePcd(scene.cloud, cloud_path);
  try {
    model::WriteFileAtomically(truth_path, [&](std::ostream& out) { out << yaml; });
  } catch (...) {
    fs::remove(cloud_path, ec);  // both files or neither
    throw;
  }
  std::cout << "generate: " << scene.message << "; wrote " << cloud_path << " and " << truth_path
            << "\n";
  return 0;
}

}  // namespace
}  // namespace internal

void AddGenerateCommand(CLI::App& app, Runner* runner) {
  auto o = std::make_shared<internal::GenerateOptions>();
  auto* sub = app.add_subcommand(
      "generate",
      "Draw a synthetic scene of known primitives (a tabletop by default); write its cloud "
      "(DIR/cloud.pcd, in the cloud's own frame) and ground truth (DIR/truth.yaml, same frame).");
  sub->add_option("--seed", o->seed, "Random seed, a whole number (default 1)");
  sub->add_option("--scene", o->scene,
                  "Scene kind (default tabletop): " + internal::Joined(sim::SceneKinds(), ",") +
                      " (docs/sim.md)");
  sub->add_flag("--wide-sizes", o->wide_sizes,
                "Wider object sizes, shapes and materials (the `wide` kind turns it on)");
  sub->add_option("--objects", o->objects,
                  "Number of objects: N or MIN-MAX, within 0..6 (default 1-4)");
  sub->add_option("--kinds", o->kinds,
                  "Comma-separated kinds to draw from (default all): sphere,cylinder,"
                  "lying_cylinder,cone,lying_cone,box,mug,flask");
  sub->add_flag("--no-noise", o->no_noise, "Exact depths: no sensor noise, no outliers");
  sub->add_flag("--no-clutter", o->no_clutter, "No clutter: only the objects and the table");
  sub->add_option("--out", o->out, "Output folder (created if needed)")->required();
  sub->callback([runner, o] { *runner = [o]() { return internal::RunGenerate(*o); }; });
}

}  // namespace app
