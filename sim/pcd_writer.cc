#include "sim/pcd_writer.h"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "model/atomic_file.h"

namespace sim {
namespace internal {
namespace {

// The shortest text that reads back as the same double; "0" for either zero.
std::string Shortest(double x) {
  if (x == 0) return "0";
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, res.ptr);
}

// "tx ty tz qw qx qy qz" (the PCD spec's VIEWPOINT order), w >= 0.
std::string Viewpoint(const Eigen::Isometry3d& X) {
  if (X.matrix() == Eigen::Matrix4d::Identity()) return "0 0 0 1 0 0 0";
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  const Eigen::Vector3d& t = X.translation();
  std::string s;
  for (double v : {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()})
    s += (s.empty() ? "" : " ") + Shortest(v);
  return s;
}

}  // namespace
}  // namespace internal

void WritePcd(std::ostream& out, const OrganizedCloud& cloud) {
  const size_t n = static_cast<size_t>(cloud.width) * static_cast<size_t>(cloud.height);
  if (cloud.width < 0 || cloud.height < 0 || cloud.points.size() != n) {
    throw std::invalid_argument("WritePcd: " + std::to_string(cloud.points.size()) +
                                " points for width " + std::to_string(cloud.width) + " x height " +
                                std::to_string(cloud.height));
  }
  if (!cloud.viewpoint.matrix().allFinite())
    throw std::invalid_argument("WritePcd: viewpoint must be finite");
  out << "# .PCD v0.7 - Point Cloud Data file format\n"
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      << "WIDTH " << cloud.width << "\nHEIGHT " << cloud.height << "\n"
      << "VIEWPOINT " << internal::Viewpoint(cloud.viewpoint) << "\nPOINTS " << n
      << "\nDATA binary\n";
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
