#pragma once
/// @file
/// The manifest of a batch (`primgrasp batch`, docs/batch.md): the inputs to plan, one a line,
/// each optionally with a truth model to evaluate the plan against, and the deterministic shares
/// (shards) of it that separate runs take.
///
/// A line is `INPUT [TRUTH]`: a cloud (.pcd, .ply) or a primitive model (.yaml, .yml), then a
/// model; `#` starts a comment; blank lines are skipped; relative paths are relative to the
/// manifest's folder. An INPUT with a wildcard (`*`, `?`, `[`) is a pattern: every matching file,
/// in byte order of its path; its TRUTH may hold one `*`, replaced by what the INPUT's single `*`
/// matched (`scenes/*/cloud.pcd scenes/*/truth.yaml`). Files are not opened here: a missing or
/// bad input is that item's error when it runs.

#include <cstddef>
#include <string>
#include <vector>

namespace pipeline {

/// One input of a batch.
struct BatchItem {
  int index = 0;      ///< 0-based position in the manifest (after patterns are expanded).
  std::string name;   ///< Its output folder's name: unique in the manifest, the same every run.
  std::string input;  ///< As the manifest gives it (a pattern's match relative to the manifest).
  std::string truth;  ///< Ditto; empty: none.
  std::string input_path;  ///< The file to read: `input` resolved against the manifest's folder.
  std::string truth_path;  ///< Ditto for `truth`; empty: none.
  int line = 0;            ///< 1-based line of the manifest it comes from.
};

struct BatchManifest {
  std::string path;  ///< The manifest file, as the user named it.
  std::vector<BatchItem> items;
};

/// The most folder entries the patterns of one manifest may look at while they are expanded (a
/// lab's dataset folder has thousands; listing this many takes about a second): beyond, the
/// manifest is refused naming the pattern.
inline constexpr size_t kMaxPatternEntries = 250000;

/// Parses manifest text; `source` names it in errors, `base_dir` is the folder relative paths
/// start from (patterns are expanded there). Throws std::runtime_error "SOURCE:LINE: what" for a
/// line with more than two fields, an input that is neither a cloud nor a model, a truth that is
/// not a model, a truth with a `*` whose input is not a pattern of exactly one `*`, a pattern
/// that matches no file or takes the manifest past kMaxPatternEntries folder entries, a NUL byte, and
/// for a manifest without any item.
BatchManifest ParseBatchManifest(const std::string& text, const std::string& source,
                                 const std::string& base_dir);

/// Reads the manifest file at `path` (ParseBatchManifest with the file's folder as base). Throws
/// std::runtime_error naming the file when it cannot be read.
BatchManifest ReadBatchManifest(const std::string& path);

/// The output folder name of an input as the manifest names it: the path without its extension,
/// every run of characters other than letters, digits and '-' replaced by one '_', leading and
/// trailing '_' dropped ("item" when nothing is left). Without a '.', a name is never one of the
/// batch's own files (summary.jsonl, ...) nor a temporary folder (<name>.tmp-XXXXXX).
/// ParseBatchManifest makes names unique by appending "-2", "-3", ... to the later ones, in
/// manifest order.
std::string BatchItemName(const std::string& input);

/// A deterministic share of a manifest: item k belongs to shard k % count.
struct Shard {
  int index = 0;  ///< 0-based, < count.
  int count = 1;

  /// "I/N" with 0 <= I < N; throws std::invalid_argument naming --shard and the text otherwise.
  static Shard Parse(const std::string& text);
  bool Holds(int item_index) const { return item_index % count == index; }
  std::string ToString() const;
};

/// The items of `manifest` in `shard`, in manifest order.
std::vector<BatchItem> ShardItems(const BatchManifest& manifest, const Shard& shard);

}  // namespace pipeline
