#include "model/mesh_properties.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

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
  // For each undirected edge (lo, hi): how often it runs lo->hi and hi->lo.
  std::map<std::pair<int, int>, std::pair<int, int>> uses;
  std::set<int> used;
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
      used.insert(u);
      auto& c = uses[{std::min(u, v), std::max(u, v)}];
      (u < v ? c.first : c.second)++;
    }
  }
  t.vertices = static_cast<int>(used.size());
  t.edges = static_cast<int>(uses.size());
  for (const auto& [edge, c] : uses) {
    const int n = c.first + c.second;
    if (n == 1) {
      ++t.boundary_edges;
    } else if (n > 2) {
      ++t.non_manifold_edges;
    } else if (c.first != 1) {
      ++t.misoriented_edges;
    }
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
