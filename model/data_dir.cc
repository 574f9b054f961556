#include "model/data_dir.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace model {
namespace {

namespace fs = std::filesystem;

// The file (executable or shared object) this function's code was loaded from.
fs::path ThisBinary() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&ThisBinary), &info) != 0 && info.dli_fname != nullptr &&
      info.dli_fname[0] != '\0') {
    std::error_code ec;
    const fs::path p = fs::canonical(info.dli_fname, ec);
    if (!ec) return p;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

}  // namespace

std::vector<std::string> DataDirCandidates() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("PRIMGRASP_DATA_DIR"); env != nullptr && env[0] != '\0') {
    dirs.emplace_back(env);
  }
  const fs::path binary = ThisBinary();
  if (!binary.empty()) {
    std::error_code ec;
    for (fs::path dir = binary.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      const fs::path share = dir / "share" / "primgrasp";
      if (fs::is_directory(share, ec)) dirs.push_back(share.string());
      if (dir == dir.root_path()) break;
    }
    dirs.push_back((binary.parent_path() / ".." / "data").lexically_normal().string());
  }
  dirs.push_back((fs::path(PRIMGRASP_SOURCE_ROOT) / "data").string());
  return dirs;
}

std::string FindBundledDir(const std::string& relative, const std::string& marker,
                           const std::string& what) {
  std::string list;
  for (const std::string& data : DataDirCandidates()) {
    const fs::path dir = fs::path(data) / relative;
    std::error_code ec;
    if (fs::is_regular_file(dir / marker, ec)) return dir.string();
    list += (list.empty() ? "" : ", ") + dir.string();
  }
  throw std::runtime_error(what + " is not in any of: " + list);
}

}  // namespace model
