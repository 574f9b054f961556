#include "pipeline/batch_run.h"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "model/atomic_file.h"
#include "model/shapes.h"
#include "pipeline/cloud_options.h"
#include "pipeline/evaluate.h"
#include "pipeline/plan_files.h"

namespace pipeline {
namespace internal {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kBatchFormat = "primgrasp-batch-1";

std::string KindOf(const model::SceneObject& object) {
  std::set<std::string> types;
  for (const model::Primitive& p : object.primitives) types.insert(model::TypeName(p.shape));
  std::string kind;
  for (const std::string& t : types) kind += (kind.empty() ? "" : "+") + t;
  return kind.empty() ? "mesh" : kind;
}

std::vector<BatchObject> Objects(const model::Scene& scene, const std::vector<int>& targets,
                                 const std::vector<planning::ObjectPlan>& plans) {
  std::vector<BatchObject> objects;
  for (size_t i = 0; i < plans.size(); ++i) {
    const planning::ObjectPlan& p = plans[i];
    BatchObject o;
    o.name = p.object;
    o.kind = KindOf(scene.objects[targets[i]]);
    o.graspable = p.graspable;
    o.tested = p.stats.tested;
    o.force_closure = p.stats.force_closure;
    o.seconds = p.stats.seconds;
    if (!p.ranked.empty()) {
      o.top1_epsilon = p.ranked[0].quality.epsilon;
      o.top1_force_closure = p.ranked[0].quality.force_closure;
    }
    objects.push_back(o);
  }
  return objects;
}

// Re-executes the grasps of <dir>/grasps.json on the truth, writes <dir>/evaluate.json and adds
// each object's verdicts.
void EvaluateTruth(const BatchItem& item, const BatchItemOptions& options, const std::string& dir,
                   std::vector<BatchObject>* objects) {
  EvaluateOptions eo;
  eo.hand_dir = options.hand_dir;
  eo.hand_material = options.hand_material;
  eo.threads = options.plan.threads;
  const GraspsEvaluation e =
      EvaluateGraspsFile((fs::path(dir) / "grasps.json").string(), item.truth_path, eo);
  const std::string text = VerdictsJson(e).dump(1) + "\n";
  model::WriteFileAtomically((fs::path(dir) / "evaluate.json").string(),
                             [&](std::ostream& out) { out << text; });
  size_t v = 0;
  for (size_t i = 0; i < e.file.objects.size(); ++i) {
    const std::vector<ListedGrasp>& grasps = e.file.objects[i].grasps;
    BatchObject::Truth t;
    for (size_t g = 0; g < grasps.size(); ++g, ++v) {
      const Verdict& verdict = e.verdicts[v];
      if (g == 0) {
        t.top1_closed_on = verdict.closed_on;
        t.top1_holds = verdict.force_closure;
      }
      if (g < 5) {
        ++t.top5;
        t.top5_hold += verdict.force_closure ? 1 : 0;
      }
    }
    if (i < objects->size()) (*objects)[i].truth = t;
  }
}

Json BatchInfo(const BatchManifest& manifest, const Shard& shard, const BatchItemOptions& item) {
  return Json{{"format", kBatchFormat},
              {"manifest", manifest.path},
              {"items", manifest.items.size()},
              {"shard", shard.ToString()},
              {"options", BatchOptionsJson(item)}};
}

// Checks that the run in `dir` (its batch.json) is of this manifest and shard.
void CheckResumable(const std::string& info_path, const Json& expected) {
  std::ifstream in(info_path);
  Json found;
  try {
    found = Json::parse(in);
  } catch (const Json::exception& e) {
    throw std::runtime_error(info_path + ": not a batch's batch.json: " + e.what());
  }
  for (const char* key : {"items", "shard"}) {
    if (!found.contains(key) || found[key] != expected[key]) {
      throw std::runtime_error(info_path + ": " + key + " is " +
                               (found.contains(key) ? found[key].dump() : "missing") +
                               " but this run's is " + expected[key].dump() +
                               ": resume with the same manifest and --shard");
    }
  }
  const std::string differs =
      BatchOptionsDiffer(found.value("options", Json::object()), expected["options"]);
  if (!differs.empty()) {
    throw std::runtime_error(info_path + ": options." + differs +
                             " this run's: resume with the same plan options");
  }
}

// Holds an exclusive lock on a file (batch.json) while it lives, so that two runs never write
// one folder at once (a task started again while the first still runs).
class FolderLock {
 public:
  explicit FolderLock(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw std::runtime_error(path + ": another run is writing this folder");
    }
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// Appends lines to summary.jsonl, each with one write() so that a kill leaves at most a torn
// last line.
class SummaryAppender {
 public:
  explicit SummaryAppender(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  }
  ~SummaryAppender() { ::close(fd_); }
  SummaryAppender(const SummaryAppender&) = delete;
  SummaryAppender& operator=(const SummaryAppender&) = delete;
  void Append(const std::string& line) {
    const std::string text = line + "\n";
    size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error(path_ + ": cannot write: " + std::strerror(errno));
      done += static_cast<size_t>(n);
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
};

void WriteText(const fs::path& path, const std::string& text) {
  model::WriteFileAtomically(path.string(), [&](std::ostream& out) { out << text; });
}

// Runs one item into DIR/<name>.tmp-XXXXXX, renamed to DIR/<name> when it is complete. A failure
// is the item's "error" summary; its temporary folder is removed.
BatchItemSummary RunInFolder(const BatchItem& item, const hand::HandModel& hand,
                             const BatchItemOptions& options, const fs::path& out) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path final_dir = out / item.name;
  std::string tmp_template = (out / (item.name + ".tmp-XXXXXX")).string();
  BatchItemSummary s;
  std::string tmp;
  try {
    if (::mkdtemp(tmp_template.data()) == nullptr) {
      throw std::runtime_error(tmp_template + ": cannot create: " + std::strerror(errno));
    }
    tmp = tmp_template;
    s = RunBatchItem(item, hand, options, tmp);
    fs::remove_all(final_dir);
    fs::rename(tmp, final_dir);
  } catch (const std::exception& e) {
    // An item's failure is its result: the batch goes on. A file of the temporary folder is
    // named as the item's (<name>/grasps.json), the same in every run and shard.
    s = BatchItemSummary{};
    s.status = "error";
    s.message = e.what();
    if (!tmp.empty()) {
      for (size_t at = s.message.find(tmp); at != std::string::npos;
           at = s.message.find(tmp, at + item.name.size())) {
        s.message.replace(at, tmp.size(), item.name);
      }
      fs::remove_all(tmp);
    }
    fs::remove_all(final_dir);
  }
  s.index = item.index;
  s.item = item.name;
  s.input = item.input;
  s.truth = item.truth;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace
}  // namespace internal

nlohmann::ordered_json BatchOptionsJson(const BatchItemOptions& o) {
  const PlanOptions& p = o.plan;
  const CloudPlanOptions& c = o.cloud;
  nlohmann::ordered_json j{{"object", p.object},
                           {"density", p.density},
                           {"parallel_planes", p.parallel_planes},
                           {"divisions", p.divisions},
                           {"rotations", p.rotations},
                           {"flips", p.flips},
                           {"seed", p.seed},
                           {"volume", p.volume},
                           {"support", p.support},
                           {"hand", o.hand_dir},
                           {"hand_material", o.hand_material},
                           {"reproducible", o.reproducible},
                           {"units", c.cloud.units},
                           {"max_range", c.cloud.max_range},
                           {"voxel_size", c.cloud.voxel_size},
                           {"up", c.cloud.up},
                           {"sensor", c.cloud.sensor},
                           {"frame", c.cloud.frame},
                           {"octree_resolution", c.octree_resolution},
                           {"unknown", c.unknown},
                           {"roi_margin", c.roi_margin},
                           {"object_mesh", c.object_mesh},
                           {"ranking", c.ranking}};
  // Only when set, so that a summary written without it still matches a run that sets none.
  if (!c.ranking_without.empty()) j["ranking_without"] = c.ranking_without;
  if (p.object_density != PlanOptions{}.object_density) j["object_density"] = p.object_density;
  return j;
}

std::string BatchOptionsDiffer(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b) {
  for (auto it = b.begin(); it != b.end(); ++it) {
    const bool has = a.contains(it.key());
    if (!has || a[it.key()] != it.value()) {
      return it.key() + " is " + (has ? a[it.key()].dump() : std::string("missing")) + ", not " +
             it.value().dump() + " as";
    }
  }
  for (auto it = a.begin(); it != a.end(); ++it) {
    if (!b.contains(it.key())) return it.key() + " is " + it.value().dump() + ", missing in";
  }
  return "";
}

BatchItemSummary RunBatchItem(const BatchItem& item, const hand::HandModel& hand,
                              const BatchItemOptions& options, const std::string& dir) {
  const PlanFileInfo info{item.input_path, options.plan.seed, options.reproducible};
  PlanOptions plan = options.plan;
  plan.progress = {};
  BatchItemSummary s;
  if (IsCloudPath(item.input_path)) {
    CloudPlanOptions cs = options.cloud;
    cs.mesh_dir = dir;
    cs.message = {};
    const CloudPlan result = PlanCloud(item.input_path, hand, plan, cs);
    WriteCloudPlanFiles(result, hand, info, dir);
    s.objects = internal::Objects(result.fit.scene, result.targets, result.plans);
    if (options.extra_outputs) options.extra_outputs({&result, nullptr, nullptr}, dir);
  } else {
    const model::Scene scene = model::LoadScene(item.input_path);
    const ScenePlan result = PlanScene(scene, item.input_path, hand, plan);
    WriteGraspsJson(scene, result.plans, hand, info, dir);
    s.objects = internal::Objects(scene, result.targets, result.plans);
    if (options.extra_outputs) options.extra_outputs({nullptr, &scene, &result}, dir);
  }
  if (!item.truth_path.empty()) internal::EvaluateTruth(item, options, dir, &s.objects);
  return s;
}

BatchRunResult RunBatch(const BatchManifest& manifest, const std::string& out_dir,
                        const hand::HandModel& hand, const BatchOptions& options) {
  namespace fs = std::filesystem;
  if (options.jobs < 1) {
    throw std::invalid_argument("--jobs: must be >= 1; got " + std::to_string(options.jobs));
  }
  if (options.threads < 0) {
    throw std::invalid_argument("--threads: must be >= 0; got " + std::to_string(options.threads));
  }
  std::string error;
  if (!options.item.cloud.IsValid(&error)) throw std::invalid_argument(error);
  MakePlannerOptions(options.item.plan);  // Throws for invalid plan options.

  const fs::path out = fs::absolute(out_dir);
  fs::create_directories(out);
  const fs::path info_path = out / "batch.json";
  const fs::path summary_path = out / "summary.jsonl";
  const internal::Json info = internal::BatchInfo(manifest, options.shard, options.item);
  if (!options.resume) {
    if (fs::exists(info_path) || fs::exists(summary_path)) {
      throw std::runtime_error(out_dir +
                               " already holds a batch (batch.json, summary.jsonl): pass --resume "
                               "to finish it, or choose another --out");
    }
    internal::WriteText(info_path, info.dump(1) + "\n");
  } else if (fs::exists(info_path)) {
    internal::CheckResumable(info_path.string(), info);
  } else {
    internal::WriteText(info_path, info.dump(1) + "\n");
  }
  const internal::FolderLock lock(info_path.string());
  // Folders of items a killed run was writing (item names hold no '.': BatchItemName).
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(out)) {
    if (entry.is_directory() &&
        entry.path().filename().string().find(".tmp-") != std::string::npos) {
      stale.push_back(entry.path());
    }
  }
  for (const fs::path& p : stale) fs::remove_all(p);

  // What earlier runs finished (a torn last line cut off).
  std::vector<std::string> lines = ReadBatchSummary(summary_path.string(), options.resume);
  std::set<int> finished;
  for (size_t i = 0; i < lines.size(); ++i) {
    const nlohmann::json j =
        ParseBatchSummaryLine(lines[i], summary_path.string(), static_cast<int>(i + 1));
    const int index = j["index"].get<int>();
    const std::string name = j["item"].get<std::string>();
    if (index >= static_cast<int>(manifest.items.size()) || manifest.items[index].name != name ||
        !options.shard.Holds(index)) {
      throw std::runtime_error(summary_path.string() + ":" + std::to_string(i + 1) + ": item '" +
                               name + "' (index " + std::to_string(index) +
                               ") is not this manifest's shard " + options.shard.ToString() +
                               ": the manifest changed since the run began");
    }
    finished.insert(index);
  }
  const std::vector<BatchItem> shard_items = ShardItems(manifest, options.shard);
  std::vector<BatchItem> todo;
  for (const BatchItem& item : shard_items) {
    if (finished.count(item.index) == 0) todo.push_back(item);
  }

  BatchItemOptions item_options = options.item;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = options.threads > 0 ? options.threads : cores;
  const int jobs = std::min<int>(options.jobs, std::max<size_t>(1, todo.size()));
  item_options.plan.threads = std::max(1, threads / jobs);

  if (options.on_start) {
    options.on_start(static_cast<int>(todo.size()),
                     static_cast<int>(shard_items.size() - todo.size()));
  }
  internal::SummaryAppender appender(summary_path.string());
  std::mutex mutex;
  std::atomic<size_t> next{0};
  int done = 0;
  auto work = [&] {
    for (size_t k = next++; k < todo.size(); k = next++) {
      const BatchItemSummary s = internal::RunInFolder(todo[k], hand, item_options, out);
      const std::string line = BatchSummaryLine(s);
      std::lock_guard<std::mutex> lock(mutex);
      appender.Append(line);
      lines.push_back(line);
      ++done;
      if (options.on_item) options.on_item(s, done, static_cast<int>(todo.size()));
    }
  };
  // A worker that fails (the summary cannot be written) stops the others after their item.
  std::exception_ptr failure;
  auto guarded = [&] {
    try {
      work();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      next = todo.size();
    }
  };
  std::vector<std::thread> workers;
  for (int j = 1; j < jobs; ++j) workers.emplace_back(guarded);
  guarded();
  for (auto& w : workers) w.join();
  if (failure) std::rethrow_exception(failure);

  // Every item of the shard is in the summary: in manifest order, with its table.
  lines = SortBatchSummary(std::move(lines), summary_path.string());
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  internal::WriteText(summary_path, text);
  BatchRunResult result;
  result.shard_items = static_cast<int>(shard_items.size());
  result.skipped = static_cast<int>(shard_items.size() - todo.size());
  for (const std::string& l : lines) {
    if (nlohmann::json::parse(l)["status"] != "ok") ++result.errors;
  }
  result.table = BatchTable(lines);
  internal::WriteText(out / "table.txt", result.table);
  return result;
}

}  // namespace pipeline
