// Where the hand bundled with primgrasp lives: beside the executable's build
// folder, else in the source tree it was built from.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "hand/hand_model.h"

namespace hand {

std::string BundledHandDir() {
  namespace fs = std::filesystem;
  std::vector<fs::path> tried;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    tried.push_back((exe.parent_path() / ".." / "data" / "hands" / "barrett")
                        .lexically_normal());
  tried.push_back(fs::path(PRIMGRASP_SOURCE_ROOT) / "data" / "hands" /
                  "barrett");
  for (const auto& dir : tried) {
    if (fs::is_regular_file(dir / "hand.urdf", ec)) return dir.string();
  }
  std::string list;
  for (const auto& dir : tried)
    list += (list.empty() ? "" : ", ") + dir.string();
  throw std::runtime_error("the bundled hand is not in any of: " + list +
                           " (give one with --hand DIR)");
}

}  // namespace hand
