#include "model/mesh.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "model/input_limits.h"

namespace model {

void TriangleMesh::Append(const TriangleMesh& other) {
  const int base = static_cast<int>(vertices.size());
  const bool keep_colors = !colors.empty() || (!other.colors.empty() && vertices.empty());
  if (keep_colors && colors.size() < vertices.size())
    colors.resize(vertices.size(), {200, 200, 200});
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
  if (keep_colors) {
    if (other.colors.size() == other.vertices.size()) {
      colors.insert(colors.end(), other.colors.begin(), other.colors.end());
    } else {
      colors.resize(vertices.size(), {200, 200, 200});
    }
  }
}

void TriangleMesh::Paint(std::array<std::uint8_t, 3> color) {
  colors.assign(vertices.size(), color);
}

TriangleMesh TriangleMesh::Transformed(const Eigen::Isometry3d& X_AB) const {
  TriangleMesh out = *this;
  for (auto& v : out.vertices) v = X_AB * v;
  return out;
}

Eigen::Vector3d TriangleMesh::FaceNormal(int t) const {
  const auto& f = triangles[t];
  const Eigen::Vector3d n =
      (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

Eigen::AlignedBox3d TriangleMesh::Bounds() const {
  Eigen::AlignedBox3d box;
  if (vertices.empty())
    return Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (const auto& v : vertices) box.extend(v);
  return box;
}

void TriangleMesh::Validate(const std::string& what) const {
  const int n = static_cast<int>(vertices.size());
  for (int i = 0; i < n; ++i) {
    if (!vertices[i].allFinite()) {
      throw std::invalid_argument(what + ": vertex " + std::to_string(i) + " is not finite");
    }
  }
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (triangles[t][k] < 0 || triangles[t][k] >= n) {
        throw std::invalid_argument(what + ": triangle " + std::to_string(t) +
                                    " has vertex index " + std::to_string(triangles[t][k]) +
                                    " outside [0, " + std::to_string(n) + ")");
      }
    }
  }
  if (!colors.empty() && colors.size() != vertices.size()) {
    throw std::invalid_argument(what + ": " + std::to_string(colors.size()) + " colours for " +
                                std::to_string(n) + " vertices");
  }
}

namespace internal {
namespace {

// A surface of revolution about z through the given (radius, z) profile, from bottom to top.
// A profile point of radius 0 becomes a single pole vertex.
TriangleMesh Revolve(const std::vector<std::pair<double, double>>& profile, int segments) {
  TriangleMesh m;
  std::vector<std::vector<int>> rings;
  for (const auto& [r, z] : profile) {
    std::vector<int> ring;
    if (r <= 0) {
      ring.push_back(static_cast<int>(m.vertices.size()));
      m.vertices.emplace_back(0, 0, z);
    } else {
      for (int s = 0; s < segments; ++s) {
        const double a = 2 * M_PI * s / segments;
        ring.push_back(static_cast<int>(m.vertices.size()));
        m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
      }
    }
    rings.push_back(ring);
  }
  for (size_t i = 0; i + 1 < rings.size(); ++i) {
    const auto& lo = rings[i];
    const auto& hi = rings[i + 1];
    for (int s = 0; s < segments; ++s) {
      const int s1 = (s + 1) % segments;
      if (lo.size() == 1 && hi.size() == 1) continue;
      if (lo.size() == 1) {
        m.triangles.emplace_back(lo[0], hi[s1], hi[s]);
      } else if (hi.size() == 1) {
        m.triangles.emplace_back(lo[s], lo[s1], hi[0]);
      } else {
        m.triangles.emplace_back(lo[s], lo[s1], hi[s1]);
        m.triangles.emplace_back(lo[s], hi[s1], hi[s]);
      }
    }
  }
  return m;
}

}  // namespace
}  // namespace internal

TriangleMesh Tessellate(const Shape& shape, int segments) {
  if (segments < 8)
    throw std::invalid_argument("Tessellate: segments must be >= 8; got " +
                                std::to_string(segments));
  using internal::Revolve;
  if (const auto* s = std::get_if<Sphere>(&shape)) {
    std::vector<std::pair<double, double>> profile;
    const int rings = segments / 2;
    for (int i = 0; i <= rings; ++i) {
      const double phi = M_PI * i / rings;  // from the south pole
      profile.emplace_back(i == 0 || i == rings ? 0.0 : s->radius() * std::sin(phi),
                           -s->radius() * std::cos(phi));
    }
    return Revolve(profile, segments);
  }
  if (const auto* c = std::get_if<Cylinder>(&shape)) {
    const double h = c->height() / 2;
    return Revolve({{0, -h}, {c->radius(), -h}, {c->radius(), h}, {0, h}}, segments);
  }
  if (const auto* c = std::get_if<Cone>(&shape)) {
    const double h = c->height() / 2;
    return Revolve({{0, -h}, {c->radius(), -h}, {0, h}}, segments);
  }
  const Eigen::Vector3d e = std::get<Box>(shape).size() / 2;
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? e.x() : -e.x(), (i & 2) ? e.y() : -e.y(),
                            (i & 4) ? e.z() : -e.z());
  }
  const int f[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                        {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& t : f) m.triangles.emplace_back(t[0], t[1], t[2]);
  return m;
}

void WritePly(std::ostream& out, const TriangleMesh& mesh) {
  mesh.Validate("WritePly");
  const bool color = !mesh.colors.empty();
  out << "ply\nformat binary_little_endian 1.0\ncomment primgrasp mesh, metres\n"
      << "element vertex " << mesh.vertices.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n";
  if (color) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "element face " << mesh.triangles.size() << "\n"
      << "property list uchar int vertex_indices\nend_header\n";
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const float xyz[3] = {static_cast<float>(mesh.vertices[i].x()),
                          static_cast<float>(mesh.vertices[i].y()),
                          static_cast<float>(mesh.vertices[i].z())};
    out.write(reinterpret_cast<const char*>(xyz), sizeof(xyz));
    if (color) out.write(reinterpret_cast<const char*>(mesh.colors[i].data()), 3);
  }
  for (const auto& t : mesh.triangles) {
    const unsigned char n = 3;
    const std::int32_t idx[3] = {t[0], t[1], t[2]};
    out.write(reinterpret_cast<const char*>(&n), 1);
    out.write(reinterpret_cast<const char*>(idx), sizeof(idx));
  }
}

namespace internal {
namespace {

// A PLY scalar type, resolved from its name once per header.
enum class PlyType { kNone, kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

PlyType TypeOf(const std::string& t) {
  if (t == "char" || t == "int8") return PlyType::kInt8;
  if (t == "uchar" || t == "uint8") return PlyType::kUint8;
  if (t == "short" || t == "int16") return PlyType::kInt16;
  if (t == "ushort" || t == "uint16") return PlyType::kUint16;
  if (t == "int" || t == "int32") return PlyType::kInt32;
  if (t == "uint" || t == "uint32") return PlyType::kUint32;
  if (t == "float" || t == "float32") return PlyType::kFloat32;
  if (t == "double" || t == "float64") return PlyType::kFloat64;
  return PlyType::kNone;
}

struct PlyProperty {
  std::string name, type, count_type;  // count_type non-empty for lists
  PlyType value = PlyType::kNone, count = PlyType::kNone;
};
struct PlyElement {
  std::string name;
  long count = 0;
  std::vector<PlyProperty> props;
};

template <class T>
double ReadAs(std::istream& in) {
  T v;
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  return in ? static_cast<double>(v) : std::nan("");
}

double ReadBinary(std::istream& in, PlyType t) {
  switch (t) {
    case PlyType::kInt8:
      return ReadAs<std::int8_t>(in);
    case PlyType::kUint8:
      return ReadAs<std::uint8_t>(in);
    case PlyType::kInt16:
      return ReadAs<std::int16_t>(in);
    case PlyType::kUint16:
      return ReadAs<std::uint16_t>(in);
    case PlyType::kInt32:
      return ReadAs<std::int32_t>(in);
    case PlyType::kUint32:
      return ReadAs<std::uint32_t>(in);
    case PlyType::kFloat32:
      return ReadAs<float>(in);
    case PlyType::kFloat64:
      return ReadAs<double>(in);
    case PlyType::kNone:
      break;
  }
  return std::nan("");
}

}  // namespace
}  // namespace internal

TriangleMesh ReadPly(const std::string& path) {
  using namespace internal;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": cannot open PLY file");
  CheckFileSize(path, kMaxMeshFileBytes, "a mesh file");  // before open: a FIFO blocks
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open PLY file");
  const long file_bytes = static_cast<long>(std::filesystem::file_size(path));
  std::string line;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0)
    throw std::runtime_error(path + ": not a PLY file (no 'ply' magic)");
  std::string format;
  std::vector<PlyElement> elements;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      ls >> format;
    } else if (word == "element") {
      PlyElement e;
      ls >> e.name >> e.count;
      if (!ls || e.count < 0) throw std::runtime_error(path + ": bad element line '" + line + "'");
      // Each element takes a byte or more: a count beyond the file's size is refused, not looped.
      if (e.count > file_bytes) {
        throw std::runtime_error(path + ": element '" + e.name + "' declares " +
                                 std::to_string(e.count) + " entries, more than the file's " +
                                 std::to_string(file_bytes) + " bytes can hold");
      }
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) throw std::runtime_error(path + ": property before any element");
      PlyProperty p;
      ls >> p.type;
      if (p.type == "list") {
        ls >> p.count_type >> p.type;
      }
      ls >> p.name;
      p.value = TypeOf(p.type);
      if (!p.count_type.empty()) p.count = TypeOf(p.count_type);
      if (p.value == PlyType::kNone || (!p.count_type.empty() && p.count == PlyType::kNone)) {
        throw std::runtime_error(path + ": unknown property type in '" + line + "'");
      }
      elements.back().props.push_back(p);
    } else if (word == "end_header") {
      break;
    }
  }
  if (!in) throw std::runtime_error(path + ": PLY header has no end_header");
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian") {
    throw std::runtime_error(path + ": PLY format '" + format +
                             "' not supported (ascii or binary_little_endian)");
  }
  TriangleMesh mesh;
  for (const auto& e : elements) {
    int ix = -1, iy = -1, iz = -1;
    for (size_t k = 0; k < e.props.size(); ++k) {
      if (e.props[k].name == "x") ix = static_cast<int>(k);
      if (e.props[k].name == "y") iy = static_cast<int>(k);
      if (e.props[k].name == "z") iz = static_cast<int>(k);
    }
    if (e.name == "vertex" && (ix < 0 || iy < 0 || iz < 0)) {
      throw std::runtime_error(path + ": vertex element lacks x, y or z");
    }
    // One line stream and one record for every element (a stream costs more to make than a
    // binary vertex to read).
    std::istringstream ls;
    std::vector<double> scalars(e.props.size(), 0.0);
    std::vector<int> face;
    for (long i = 0; i < e.count; ++i) {
      std::fill(scalars.begin(), scalars.end(), 0.0);
      face.clear();
      if (ascii) {
        if (!std::getline(in, line)) {
          throw std::runtime_error(path + ": truncated: " + e.name + " " + std::to_string(i) +
                                   " of " + std::to_string(e.count) + " missing");
        }
        ls.clear();
        ls.str(line);
      }
      std::istream& src = ascii ? static_cast<std::istream&>(ls) : in;
      for (size_t k = 0; k < e.props.size(); ++k) {
        const auto& p = e.props[k];
        auto read = [&](PlyType t) {
          if (ascii) {
            double v;
            src >> v;
            return src ? v : std::nan("");
          }
          return ReadBinary(src, t);
        };
        if (!p.count_type.empty()) {
          const double n = read(p.count);
          if (!(n >= 0 && n < 1e6)) {
            throw std::runtime_error(path + ": truncated or bad list in " + e.name + " " +
                                     std::to_string(i));
          }
          for (int j = 0; j < static_cast<int>(n); ++j) {
            // A list that runs past the file's end stops here, before a NaN becomes an index.
            const double v = read(p.value);
            if (!src || !(std::abs(v) < 2147483647.0)) {
              throw std::runtime_error(path + ": truncated or bad list in " + e.name + " " +
                                       std::to_string(i));
            }
            face.push_back(static_cast<int>(v));
          }
        } else {
          scalars[k] = read(p.value);
        }
        if (!src) {
          throw std::runtime_error(path + ": truncated or unreadable " + e.name + " " +
                                   std::to_string(i) + " property '" + p.name + "'");
        }
      }
      if (e.name == "vertex") {
        mesh.vertices.emplace_back(scalars[ix], scalars[iy], scalars[iz]);
      } else if (e.name == "face") {
        for (size_t j = 1; j + 1 < face.size(); ++j) {
          mesh.triangles.emplace_back(face[0], face[j], face[j + 1]);
        }
      }
    }
  }
  try {
    mesh.Validate(path);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  return mesh;
}

}  // namespace model
