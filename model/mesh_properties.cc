#include "model/mesh_properties.h"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace model {

std::string MeshTopology::ToString() const {
  std::ostringstream os;
  os << "MeshTopology(vertices=" << vertices << ", edges=" << edges
     << ", triangles=" << triangles << ", boundary_edges=" << boundary_edges
     << ", non_manifold_edges=" << non_manifold_edges
     << ", misoriented_edges=" << misoriented_edges
     << ", degenerate_triangles=" << degenerate_triangles
     << ", euler_characteristic=" << euler_characteristic() << ")";
  return os.str();
}

MeshTopology AnalyzeTopology(const TriangleMesh& mesh) {
  mesh.Validate("AnalyzeTopology");
  constexpr double kMinArea =
      1e-14;  // m^2: (0.1 um)^2, far below any real facet
  MeshTopology t;
  t.triangles = static_cast<int>(mesh.triangles.size());
  // Each directed edge as (lo, hi, runs hi->lo), sorted: an undirected edge's uses lie together.
  std::vector<std::uint64_t> directed;
  directed.reserve(3 * mesh.triangles.size());
  std::vector<bool> used(mesh.vertices.size(), false);
  for (int f = 0; f < t.triangles; ++f) {
    const Eigen::Vector3i& tri = mesh.triangles[f];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      ++t.degenerate_triangles;
    } else {
      const Eigen::Vector3d& a = mesh.vertices[tri[0]];
      const double area =
          0.5 *
          (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a).norm();
      if (!(area >= kMinArea)) ++t.degenerate_triangles;
    }
    for (int k = 0; k < 3; ++k) {
      const int u = tri[k], v = tri[(k + 1) % 3];
      used[u] = true;
      const auto lo = static_cast<std::uint64_t>(std::min(u, v));
      const auto hi = static_cast<std::uint64_t>(std::max(u, v));
      directed.push_back((lo << 33) | (hi << 1) | (u < v ? 0 : 1));
    }
  }
  std::sort(directed.begin(), directed.end());
  t.vertices = static_cast<int>(std::count(used.begin(), used.end(), true));
  for (size_t i = 0; i < directed.size();) {
    size_t j = i;
    int forward = 0;
    while (j < directed.size() && (directed[j] >> 1) == (directed[i] >> 1)) {
      forward += (directed[j] & 1) == 0;
      ++j;
    }
    const size_t n = j - i;
    ++t.edges;
    if (n == 1) {
      ++t.boundary_edges;
    } else if (n > 2) {
      ++t.non_manifold_edges;
    } else if (forward != 1) {
      ++t.misoriented_edges;
    }
    i = j;
  }
  return t;
}

double SignedVolume(const TriangleMesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles) {
    v +=
        mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  return v / 6.0;
}

Eigen::Vector3d SolidCentroid(const TriangleMesh& mesh) {
  // Each triangle with the origin spans a signed tetrahedron whose centroid is
  // the mean of its four corners. Points are taken relative to the first vertex
  // so far-off meshes keep their digits.
  if (mesh.vertices.empty())
    throw std::invalid_argument("SolidCentroid: empty mesh");
  const Eigen::Vector3d o = mesh.vertices[0];
  double volume = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - o,
                          b = mesh.vertices[t[1]] - o,
                          c = mesh.vertices[t[2]] - o;
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    moment += v * (a + b + c) / 4.0;
  }
  if (!(volume > 0)) {
    std::ostringstream os;
    os << "SolidCentroid: enclosed volume must be > 0 (a closed, outward "
          "mesh); got "
       << volume << " m^3";
    throw std::invalid_argument(os.str());
  }
  return o + moment / volume;
}

}  // namespace model
