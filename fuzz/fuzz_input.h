#pragma once
// What every fuzz target shares. The loaders read paths, as the CLI does, so a target writes its
// input to a file in a folder of this process's own (on /dev/shm when there is one: no disk
// writes per execution) and calls the loader on it. A loader's std::exception is the expected
// answer to bad input; anything else (a crash, a sanitizer report, a hang, another exception
// type escaping) is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace fuzz {

/// This process's scratch folder, made on first use and removed when the process exits.
inline const std::filesystem::path& ScratchDir() {
  // Never destroyed, so that the exit handler can still read it.
  static const std::filesystem::path* const dir = [] {
    std::error_code ec;
    const std::filesystem::path shm("/dev/shm");
    const std::filesystem::path root =
        std::filesystem::is_directory(shm, ec) ? shm : std::filesystem::temp_directory_path();
    auto* d = new std::filesystem::path(root / ("primgrasp-fuzz-" + std::to_string(::getpid())));
    std::filesystem::create_directories(*d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(ScratchDir(), ignored);
    });
    return d;
  }();
  return *dir;
}

/// Writes `bytes` to ScratchDir()/name (replacing it) and returns the path.
inline std::string WriteScratch(const std::string& name, std::string_view bytes) {
  const std::filesystem::path path = ScratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

/// The input cut at each occurrence of `separator` (a target reading a folder of several files
/// takes one part per file; missing parts are empty).
inline std::vector<std::string_view> SplitInput(const uint8_t* data, size_t size,
                                                std::string_view separator, size_t parts) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> out;
  while (out.size() + 1 < parts) {
    const size_t at = rest.find(separator);
    if (at == std::string_view::npos) break;
    out.push_back(rest.substr(0, at));
    rest.remove_prefix(at + separator.size());
  }
  out.push_back(rest);
  out.resize(parts);
  return out;
}

inline std::string_view AsText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Writes the input to ScratchDir()/name and calls `load` on the path: a std::exception is the
/// reader refusing bad input, the expected outcome.
template <typename Load>
int LoadScratch(const std::string& name, const uint8_t* data, size_t size, Load load) {
  const std::string path = WriteScratch(name, AsText(data, size));
  try {
    load(path);
  } catch (const std::exception&) {
  }
  return 0;
}

}  // namespace fuzz
