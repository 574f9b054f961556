#include "pipeline/batch_summary.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "model/input_limits.h"
#include "pipeline/json_read.h"

namespace pipeline {
namespace internal {
namespace {

using Json = nlohmann::ordered_json;

Json Optional(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

std::string Percent(int a, int b) {
  if (b == 0) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%d/%d = %.0f%%", a, b, 100.0 * a / b);
  return buf;
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

struct Tally {
  int objects = 0, top1_fc = 0, with_truth = 0, top1_holds = 0;
  double seconds = 0;
  void Add(const nlohmann::json& o) {
    ++objects;
    top1_fc += o.value("top1_force_closure", false) ? 1 : 0;
    seconds += o.value("seconds", 0.0);
    if (o.contains("truth")) {
      ++with_truth;
      top1_holds += o["truth"].value("top1_holds", false) ? 1 : 0;
    }
  }
};

}  // namespace
}  // namespace internal

std::string BatchSummaryLine(const BatchItemSummary& s) {
  using internal::Json;
  Json j;
  j["index"] = s.index;
  j["item"] = s.item;
  j["input"] = s.input;
  j["truth"] = s.truth.empty() ? Json(nullptr) : Json(s.truth);
  j["status"] = s.status;
  if (s.status != "ok") j["message"] = s.message;
  int force_closure = 0, hold = 0;
  std::optional<double> best;
  Json objects = Json::array();
  for (const BatchObject& o : s.objects) {
    force_closure += o.force_closure;
    if (o.top1_epsilon && (!best || *o.top1_epsilon > *best)) best = o.top1_epsilon;
    Json jo;
    jo["name"] = o.name;
    jo["kind"] = o.kind;
    jo["graspable"] = o.graspable;
    jo["tested"] = o.tested;
    jo["force_closure"] = o.force_closure;
    jo["top1_epsilon"] = internal::Optional(o.top1_epsilon);
    jo["top1_force_closure"] = o.top1_force_closure;
    jo["seconds"] = o.seconds;
    if (o.truth) {
      hold += o.truth->top1_holds ? 1 : 0;
      jo["truth"] = {{"top1_closed_on",
                      o.truth->top1_closed_on ? Json(*o.truth->top1_closed_on) : Json(nullptr)},
                     {"top1_holds", o.truth->top1_holds},
                     {"top5_hold", o.truth->top5_hold},
                     {"top5", o.truth->top5}};
    }
    objects.push_back(jo);
  }
  j["objects"] = static_cast<int>(s.objects.size());
  j["force_closure"] = force_closure;
  j["top1_epsilon"] = internal::Optional(best);
  if (!s.truth.empty()) j["top1_hold"] = hold;
  j["seconds"] = s.seconds;
  j["per_object"] = objects;
  return j.dump();
}

nlohmann::json ParseBatchSummaryLine(const std::string& line, const std::string& source,
                                     int line_number) {
  const std::string where = source + ":" + std::to_string(line_number) + ": ";
  const nlohmann::json j = ParseJsonText(line, source + ":" + std::to_string(line_number));
  if (!j.is_object()) throw std::runtime_error(where + "expected a JSON object");
  if (!j.contains("index") || !j["index"].is_number_integer() || j["index"].get<long>() < 0 ||
      j["index"].get<long>() > std::numeric_limits<int>::max()) {
    throw std::runtime_error(where + "index: expected a whole number >= 0 (an int)");
  }
  for (const char* key : {"item", "status"}) {
    if (!j.contains(key) || !j[key].is_string()) {
      throw std::runtime_error(where + key + ": expected a string");
    }
  }
  return j;
}

std::vector<std::string> ReadBatchSummary(const std::string& path, bool repair) {
  std::vector<std::string> lines;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return lines;
  model::CheckFileSize(path, model::kMaxJsonFileBytes, "a summary file");  // before open: a FIFO
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  size_t start = 0;
  int number = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    ++number;
    if (end == std::string::npos) {
      // A torn last line: the run was killed while writing it.
      if (!repair) {
        throw std::runtime_error(path + ":" + std::to_string(number) +
                                 ": the last line is not complete (a killed run); run with "
                                 "--resume to repair it");
      }
      std::filesystem::resize_file(path, start);
      break;
    }
    const std::string line = text.substr(start, end - start);
    ParseBatchSummaryLine(line, path, number);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

std::vector<std::string> SortBatchSummary(std::vector<std::string> lines,
                                          const std::string& source) {
  std::vector<std::pair<long, std::string>> keyed;
  for (size_t i = 0; i < lines.size(); ++i) {
    const nlohmann::json j = ParseBatchSummaryLine(lines[i], source, static_cast<int>(i + 1));
    keyed.emplace_back(j["index"].get<long>(), std::move(lines[i]));
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 1; i < keyed.size(); ++i) {
    if (keyed[i].first == keyed[i - 1].first) {
      throw std::runtime_error(source + ": item " + std::to_string(keyed[i].first) +
                               " is listed twice (the same shard merged twice?)");
    }
  }
  std::vector<std::string> sorted;
  for (auto& k : keyed) sorted.push_back(std::move(k.second));
  return sorted;
}

std::string BatchTable(const std::vector<std::string>& lines) {
  std::map<std::string, internal::Tally> kinds;
  internal::Tally all;
  int ok = 0, errors = 0;
  double item_seconds = 0;
  std::ostringstream errs;
  for (size_t i = 0; i < lines.size(); ++i) {
    const nlohmann::json j = ParseBatchSummaryLine(lines[i], "summary", static_cast<int>(i + 1));
    item_seconds += j.value("seconds", 0.0);
    if (j["status"] != "ok") {
      ++errors;
      errs << "  " << j["item"].get<std::string>() << ": " << j.value("message", "") << "\n";
      continue;
    }
    ++ok;
    for (const auto& o : j.value("per_object", nlohmann::json::array())) {
      kinds[o.value("kind", "?")].Add(o);
      all.Add(o);
    }
  }
  std::ostringstream out;
  char row[256];
  auto print = [&](const std::string& kind, const internal::Tally& t) {
    std::snprintf(row, sizeof row, "%-20s %8d  %-18s %-18s %s\n", kind.c_str(), t.objects,
                  internal::Percent(t.top1_fc, t.objects).c_str(),
                  internal::Percent(t.top1_holds, t.with_truth).c_str(),
                  t.objects ? internal::Seconds(t.seconds / t.objects).c_str() : "-");
    out << row;
  };
  std::snprintf(row, sizeof row, "%-20s %8s  %-18s %-18s %s\n", "kind", "objects", "top-1 F-C",
                "top-1 holds", "plan time / object");
  out << row;
  for (const auto& [kind, t] : kinds) print(kind, t);
  print("all", all);
  const int items = ok + errors;
  out << "\nitems " << items << ": " << ok << " ok, " << errors << " error; time per item "
      << (items ? internal::Seconds(item_seconds / items) : "-") << ", total "
      << internal::Seconds(item_seconds) << "\n";
  if (errors > 0) out << "errors:\n" << errs.str();
  return out.str();
}

}  // namespace pipeline
