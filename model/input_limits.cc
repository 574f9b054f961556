#include "model/input_limits.h"

#include <filesystem>
#include <stdexcept>

namespace model {

void CheckFileSize(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error(path + ": no such file");
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error(path + ": not a regular file");
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot read its size: " + ec.message());
  if (bytes > max_bytes) {
    throw std::runtime_error(path + ": " + std::to_string(bytes) + " bytes, more than " + what +
                             " may have (" + std::to_string(max_bytes >> 20) + " MiB)");
  }
}

}  // namespace model
