// Writes the true meshes of the shipped object models (model/object_meshes.h)
// as <out_dir>/<name>.ply and prints what the YAML models need: triangle count,
// enclosed volume, centre of mass, bounds, and the largest distance from the
// centre of mass to the surface.
//
//   make_object_meshes data/models

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "model/atomic_file.h"
#include "model/mesh.h"
#include "model/mesh_properties.h"
#include "model/object_meshes.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <out_dir>\n", argv[0]);
    return 2;
  }
  try {
    for (const std::string& name : model::ObjectMeshNames()) {
      const model::TriangleMesh mesh = model::ObjectMesh(name);
      const model::MeshTopology topology = model::AnalyzeTopology(mesh);
      if (!topology.closed()) {
        throw std::runtime_error(
            name + ": mesh is not closed: " + topology.ToString());
      }
      const std::string path =
          (std::filesystem::path(argv[1]) / (name + ".ply")).string();
      model::WriteFileAtomically(
          path, [&](std::ostream& out) { model::WritePly(out, mesh); }, true);
      const Eigen::Vector3d com = model::SolidCentroid(mesh);
      double max_radius = 0;
      for (const auto& v : mesh.vertices)
        max_radius = std::max(max_radius, (v - com).norm());
      const Eigen::AlignedBox3d box = mesh.Bounds();
      std::printf(
          "%-8s %5zu triangles %5zu vertices %7ju bytes  volume %.4g m^3  "
          "euler %d\n"
          "         center_of_mass: [%.5f, %.5f, %.5f]  max radius %.4f m\n"
          "         bounds [%.4f, %.4f, %.4f] .. [%.4f, %.4f, %.4f]\n",
          name.c_str(), mesh.triangles.size(), mesh.vertices.size(),
          static_cast<std::uintmax_t>(std::filesystem::file_size(path)),
          model::SignedVolume(mesh), topology.euler_characteristic(), com.x(),
          com.y(), com.z(), max_radius, box.min().x(), box.min().y(),
          box.min().z(), box.max().x(), box.max().y(), box.max().z());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_object_meshes: %s\n", e.what());
    return 1;
  }
  return 0;
}
