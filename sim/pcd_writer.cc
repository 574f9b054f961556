#include "sim/pcd_writer.h"

#include <cstdint>
#include <cstring>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "model/atomic_file.h"

namespace sim {

void WritePcd(std::ostream& out, const OrganizedCloud& cloud) {
  const size_t n = static_cast<size_t>(cloud.width) * static_cast<size_t>(cloud.height);
  if (cloud.width < 0 || cloud.height < 0 || cloud.points.size() != n) {
    throw std::invalid_argument("WritePcd: " + std::to_string(cloud.points.size()) +
                                " points for width " + std::to_string(cloud.width) + " x height " +
                                std::to_string(cloud.height));
  }
  out << "# .PCD v0.7 - Point Cloud Data file format\n"
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      << "WIDTH " << cloud.width << "\nHEIGHT " << cloud.height << "\n"
      << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  // Little-endian whatever the host's byte order.
  std::vector<unsigned char> bytes(n * 12);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      uint32_t w;
      const float f = cloud.points[i][k];
      std::memcpy(&w, &f, 4);
      for (int b = 0; b < 4; ++b)
        bytes[i * 12 + k * 4 + b] = static_cast<unsigned char>(w >> (8 * b));
    }
  }
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

void WritePcd(const OrganizedCloud& cloud, const std::string& path) {
  model::WriteFileAtomically(
      path, [&](std::ostream& out) { WritePcd(out, cloud); },
      /*binary=*/true);
}

}  // namespace sim
