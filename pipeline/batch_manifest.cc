#include "pipeline/batch_manifest.h"

#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "model/input_limits.h"
#include "pipeline/cloud_options.h"

namespace pipeline {
namespace internal {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsModelPath(const std::string& path) {
  const std::string ext = Lower(fs::path(path).extension().string());
  return ext == ".yaml" || ext == ".yml";
}

bool IsPattern(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

// The fields of a line before its comment (a '#' at the start or after a blank).
std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  std::string f;
  while (in >> f) {
    if (f[0] == '#') break;
    fields.push_back(f);
  }
  return fields;
}

[[noreturn]] void Fail(const std::string& source, int line, const std::string& what) {
  throw std::runtime_error(source + ":" + std::to_string(line) + ": " + what);
}

// The files `pattern` (relative to `base`, unless absolute) matches, relative to `base` as the
// pattern was, in byte order. One path component at a time, as glob(3) does (fnmatch on a
// folder's names; a leading '.' only by a leading '.'), but counting in `examined` the folder
// entries the manifest's patterns look at: past kMaxPatternEntries it stops with an error, so
// that "/*/*/*/*" cannot walk a disk.
std::vector<std::string> Expand(const std::string& pattern, const std::string& base,
                                const std::string& source, int line, size_t* examined) {
  const bool absolute = fs::path(pattern).is_absolute();
  const std::string prefix = absolute || base.empty() ? "" : (fs::path(base) / "").string();
  std::vector<std::string> parts;
  for (size_t at = 0; at <= pattern.size();) {
    const size_t slash = std::min(pattern.find('/', at), pattern.size());
    if (slash > at) parts.push_back(pattern.substr(at, slash - at));
    at = slash + 1;
  }
  const auto join = [](const std::string& dir, const std::string& name) {
    return dir.empty() ? name : dir.back() == '/' ? dir + name : dir + "/" + name;
  };
  std::vector<std::string> paths{absolute ? "/" : ""};
  for (size_t k = 0; k < parts.size(); ++k) {
    const bool last = k + 1 == parts.size();
    std::vector<std::string> next;
    for (const std::string& dir : paths) {
      std::error_code ec;
      if (!IsPattern(parts[k])) {
        const std::string p = join(dir, parts[k]);
        if (last ? fs::is_regular_file(prefix + p, ec) : fs::is_directory(prefix + p, ec)) {
          next.push_back(p);
        }
        continue;
      }
      for (fs::directory_iterator it(prefix + (dir.empty() ? "." : dir), ec), end; !ec && it != end;
           it.increment(ec)) {
        if (++*examined > kMaxPatternEntries) {
          Fail(source, line,
               "pattern '" + pattern + "': the manifest's patterns look at more than " +
                   std::to_string(kMaxPatternEntries) + " folder entries; make them narrower");
        }
        const std::string name = it->path().filename().string();
        if (::fnmatch(parts[k].c_str(), name.c_str(), FNM_PERIOD) != 0) continue;
        std::error_code type_ec;
        if (last ? it->is_regular_file(type_ec) : it->is_directory(type_ec)) {
          next.push_back(join(dir, name));
        }
      }
    }
    paths = std::move(next);
  }
  if (parts.empty()) paths.clear();
  std::sort(paths.begin(), paths.end());
  return paths;
}

std::string Resolve(const std::string& path, const std::string& base) {
  if (path.empty()) return "";
  if (fs::path(path).is_absolute() || base.empty()) return fs::path(path).lexically_normal();
  return (fs::path(base) / path).lexically_normal().string();
}

}  // namespace
}  // namespace internal

std::string BatchItemName(const std::string& input) {
  std::string stem = input;
  const std::string ext = std::filesystem::path(input).extension().string();
  if (!ext.empty() && stem.size() > ext.size()) stem.resize(stem.size() - ext.size());
  std::string name;
  for (char c : stem) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '-';
    if (keep) {
      name += c;
    } else if (name.empty() || name.back() != '_') {
      name += '_';
    }
  }
  const size_t first = name.find_first_not_of('_');
  if (first == std::string::npos) return "item";
  name = name.substr(first);
  name.erase(name.find_last_not_of('_') + 1);
  return name;
}

BatchManifest ParseBatchManifest(const std::string& text, const std::string& source,
                                 const std::string& base_dir) {
  using internal::Fail;
  const size_t nul = text.find('\0');
  if (nul != std::string::npos) {
    Fail(source, 1 + static_cast<int>(std::count(text.begin(), text.begin() + nul, '\n')),
         "a NUL byte: a manifest is text");
  }
  BatchManifest manifest;
  manifest.path = source;
  size_t examined = 0;  // folder entries the patterns looked at
  std::istringstream in(text);
  std::string line;
  int number = 0;
  std::set<std::string> names;
  auto add = [&](const std::string& input, const std::string& truth) {
    BatchItem item;
    item.index = static_cast<int>(manifest.items.size());
    item.input = input;
    item.truth = truth;
    item.input_path = internal::Resolve(input, base_dir);
    item.truth_path = internal::Resolve(truth, base_dir);
    item.line = number;
    const std::string base = BatchItemName(input);
    item.name = base;
    for (int k = 2; names.count(item.name) > 0; ++k) item.name = base + "-" + std::to_string(k);
    names.insert(item.name);
    manifest.items.push_back(item);
  };
  while (std::getline(in, line)) {
    ++number;
    const std::vector<std::string> f = internal::Fields(line);
    if (f.empty()) continue;
    if (f.size() > 2) {
      Fail(source, number,
           "expected INPUT [TRUTH] (paths without blanks); got " + std::to_string(f.size()) +
               " fields");
    }
    const std::string& input = f[0];
    const std::string truth = f.size() > 1 ? f[1] : "";
    if (!IsCloudPath(input) && !internal::IsModelPath(input)) {
      Fail(source, number,
           "input '" + input + "': expected a cloud (.pcd, .ply) or a model (.yaml, .yml)");
    }
    if (!truth.empty() && !internal::IsModelPath(truth)) {
      Fail(source, number, "truth '" + truth + "': expected a model (.yaml, .yml)");
    }
    const bool truth_star = truth.find('*') != std::string::npos;
    if (!internal::IsPattern(input)) {
      if (internal::IsPattern(truth)) {
        Fail(source, number, "truth '" + truth + "' is a pattern but input '" + input + "' is not");
      }
      add(input, truth);
      continue;
    }
    const size_t star = input.find('*');
    const bool one_star = input.find_first_of("?[") == std::string::npos &&
                          star != std::string::npos &&
                          input.find('*', star + 1) == std::string::npos;
    if (truth_star && (!one_star || std::count(truth.begin(), truth.end(), '*') != 1 ||
                       truth.find_first_of("?[") != std::string::npos)) {
      Fail(source, number,
           "truth '" + truth +
               "': a '*' in the truth needs exactly one '*' (and no '?' or '[') in "
               "both the input and the truth");
    }
    if (!truth_star && internal::IsPattern(truth)) {
      Fail(source, number, "truth '" + truth + "': only '*' may stand in a truth pattern");
    }
    const std::vector<std::string> matches =
        internal::Expand(input, base_dir, source, number, &examined);
    if (matches.empty()) {
      Fail(source, number,
           "pattern '" + input + "' matches no file" +
               (base_dir.empty() ? std::string() : " under '" + base_dir + "'"));
    }
    for (const std::string& m : matches) {
      std::string t = truth;
      if (truth_star) {
        const size_t tail = input.size() - star - 1;
        const std::string stem = m.substr(star, m.size() - star - tail);
        t.replace(t.find('*'), 1, stem);
      }
      add(m, t);
    }
  }
  if (manifest.items.empty()) Fail(source, number, "the manifest lists no input");
  return manifest;
}

BatchManifest ReadBatchManifest(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw std::runtime_error(path + ": cannot read the manifest");
  }
  model::CheckFileSize(path, model::kMaxTextFileBytes, "a manifest");  // before open: a FIFO blocks
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the manifest");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseBatchManifest(text.str(), path, std::filesystem::path(path).parent_path().string());
}

Shard Shard::Parse(const std::string& text) {
  const auto bad = [&] {
    return std::invalid_argument("--shard: expected I/N with 0 <= I < N (e.g. 0/4); got '" + text +
                                 "'");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad();
  auto whole = [&](const std::string& s) {
    if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        })) {
      throw bad();
    }
    return std::stoi(s);
  };
  Shard s;
  s.index = whole(text.substr(0, slash));
  s.count = whole(text.substr(slash + 1));
  if (s.count < 1 || s.index >= s.count) throw bad();
  return s;
}

std::string Shard::ToString() const { return std::to_string(index) + "/" + std::to_string(count); }

std::vector<BatchItem> ShardItems(const BatchManifest& manifest, const Shard& shard) {
  std::vector<BatchItem> items;
  for (const BatchItem& item : manifest.items) {
    if (shard.Holds(item.index)) items.push_back(item);
  }
  return items;
}

}  // namespace pipeline
