#include "perception/object_mesh.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "model/mesh_properties.h"
#include "model/mesh_simplify.h"
#include "model/overloaded.h"
#include "model/scene.h"
#include "model/signed_distance.h"

namespace perception {
namespace internal {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Bad(const std::string& field, double value, const std::string& rule) {
  return "ObjectMeshOptions: " + field + " must be " + rule + "; got " + std::to_string(value);
}

// An oriented point of the completed set, in C.
struct Oriented {
  Eigen::Vector3d p, n;
};

// The point's image under the primitive's symmetry: 180° about the axis (cylinder, cone), or the
// point reflection through the centre (sphere, box). Both keep the distance to the surface.
Oriented Mirror(const model::Primitive& prim, const Oriented& q) {
  const Eigen::Vector3d c = prim.X_WP.translation();
  const bool axial = std::holds_alternative<model::Cylinder>(prim.shape) ||
                     std::holds_alternative<model::Cone>(prim.shape);
  if (!axial) return {2.0 * c - q.p, -q.n};
  const Eigen::Matrix3d R = prim.X_WP.linear() *
                            Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                            prim.X_WP.linear().transpose();
  return {c + R * (q.p - c), R * q.n};
}

// Samples of a disc of radius r in the plane z = z0 of P, spacing s, normal (0, 0, nz).
void SampleDisc(double r, double z0, double nz, double s, std::vector<Oriented>* out) {
  out->push_back({{0, 0, z0}, {0, 0, nz}});
  for (double rho = s; rho <= r + 1e-12; rho += s) {
    const int n = std::max(6, static_cast<int>(std::ceil(2 * kPi * rho / s)));
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * i / n;
      out->push_back({{rho * std::cos(a), rho * std::sin(a), z0}, {0, 0, nz}});
    }
  }
}

// Samples of the shape's surface in P with outward normals, about `s` apart.
std::vector<Oriented> SampleSurface(const model::Shape& shape, double s) {
  std::vector<Oriented> out;
  std::visit(
      model::Overloaded{
          [&](const model::Sphere& sp) {
            // Fibonacci lattice: even coverage, no poles.
            const double r = sp.radius();
            const int n = std::max(20, static_cast<int>(std::ceil(4 * kPi * r * r / (s * s))));
            const double golden = kPi * (3.0 - std::sqrt(5.0));
            for (int i = 0; i < n; ++i) {
              const double z = 1.0 - 2.0 * (i + 0.5) / n;
              const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
              const Eigen::Vector3d u(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
              out.push_back({r * u, u});
            }
          },
          [&](const model::Cylinder& c) {
            const double r = c.radius(), h = c.height();
            const int na = std::max(8, static_cast<int>(std::ceil(2 * kPi * r / s)));
            const int nz = std::max(2, static_cast<int>(std::ceil(h / s)) + 1);
            for (int k = 0; k < nz; ++k) {
              const double z = -0.5 * h + h * k / (nz - 1);
              for (int i = 0; i < na; ++i) {
                const double a = 2 * kPi * i / na;
                const Eigen::Vector3d u(std::cos(a), std::sin(a), 0);
                out.push_back({Eigen::Vector3d(r * u.x(), r * u.y(), z), u});
              }
            }
            SampleDisc(r, 0.5 * h, 1.0, s, &out);
            SampleDisc(r, -0.5 * h, -1.0, s, &out);
          },
          [&](const model::Cone& c) {
            const double r = c.radius(), h = c.height();
            const double slant = std::hypot(r, h);
            const int nl = std::max(2, static_cast<int>(std::ceil(slant / s)) + 1);
            for (int k = 0; k < nl; ++k) {
              const double f = static_cast<double>(k) / (nl - 1);  // 0 at the base, 1 at the apex
              const double rho = r * (1 - f), z = -0.5 * h + h * f;
              const int na = std::max(1, static_cast<int>(std::ceil(2 * kPi * rho / s)));
              for (int i = 0; i < na; ++i) {
                const double a = 2 * kPi * i / na;
                const Eigen::Vector3d n =
                    Eigen::Vector3d(h * std::cos(a), h * std::sin(a), r).normalized();
                out.push_back({Eigen::Vector3d(rho * std::cos(a), rho * std::sin(a), z), n});
              }
            }
            SampleDisc(r, -0.5 * h, -1.0, s, &out);
          },
          [&](const model::Box& b) {
            const Eigen::Vector3d half = 0.5 * b.size();
            for (int axis = 0; axis < 3; ++axis) {
              const int u = (axis + 1) % 3, v = (axis + 2) % 3;
              const int nu = std::max(2, static_cast<int>(std::ceil(b.size()[u] / s)) + 1);
              const int nv = std::max(2, static_cast<int>(std::ceil(b.size()[v] / s)) + 1);
              for (double sign : {-1.0, 1.0}) {
                for (int i = 0; i < nu; ++i) {
                  for (int j = 0; j < nv; ++j) {
                    Eigen::Vector3d p, n = Eigen::Vector3d::Zero();
                    p[axis] = sign * half[axis];
                    p[u] = -half[u] + b.size()[u] * i / (nu - 1);
                    p[v] = -half[v] + b.size()[v] * j / (nv - 1);
                    n[axis] = sign;
                    out.push_back({p, n});
                  }
                }
              }
            }
          },
      },
      shape);
  return out;
}

// A kd-tree over the completed points.
class Tree {
 public:
  explicit Tree(const std::vector<Oriented>& points) {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    cloud->resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      (*cloud)[i].getVector3fMap() = points[i].p.cast<float>();
    }
    tree_.setSortedResults(true);
    tree_.setInputCloud(cloud);
  }
  int Nearest(const Eigen::Vector3d& p, int k, std::vector<int>* idx,
              std::vector<float>* d2) const {
    pcl::PointXYZ q;
    q.getVector3fMap() = p.cast<float>();
    return tree_.nearestKSearch(q, k, *idx, *d2);
  }

 private:
  pcl::KdTreeFLANN<pcl::PointXYZ> tree_;
};

// Marching tetrahedra over a regular grid of values f (< 0 inside). Each cube is split into the six
// tetrahedra of the Kuhn triangulation, whose face diagonals match between neighbouring cubes, and
// vertices are shared by grid edge, so the surface has no cracks: it is closed wherever the grid's
// boundary values are outside. Triangles are counter-clockwise seen from outside.
class MarchingTetrahedra {
 public:
  MarchingTetrahedra(const Eigen::Vector3d& origin, double h, const Eigen::Vector3i& dims,
                     const std::vector<double>& f)
      : origin_(origin), h_(h), dims_(dims), f_(f) {}

  model::TriangleMesh Extract() {
    mesh_ = {};
    edge_vertex_.clear();
    // The six Kuhn tetrahedra: corners 0, e_a, e_a + e_b, 1 for each permutation (a, b, c);
    // odd permutations swap the last two corners so that every tetrahedron is positively oriented.
    std::array<std::array<int, 3>, 6> perms{
        {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
    std::array<std::array<Eigen::Vector3i, 4>, 6> tets;
    for (int t = 0; t < 6; ++t) {
      const auto& pm = perms[t];
      Eigen::Vector3i e1 = Eigen::Vector3i::Zero(), e2;
      e1[pm[0]] = 1;
      e2 = e1;
      e2[pm[1]] = 1;
      const int inversions = (pm[0] > pm[1]) + (pm[0] > pm[2]) + (pm[1] > pm[2]);
      const bool odd = inversions % 2 == 1;
      tets[t] = {Eigen::Vector3i::Zero(), e1, e2, Eigen::Vector3i::Ones()};
      if (odd) std::swap(tets[t][2], tets[t][3]);
    }
    for (int k = 0; k + 1 < dims_.z(); ++k) {
      for (int j = 0; j + 1 < dims_.y(); ++j) {
        for (int i = 0; i + 1 < dims_.x(); ++i) {
          for (const auto& tet : tets) {
            std::array<int64_t, 4> v;
            for (int c = 0; c < 4; ++c)
              v[c] = Index(i + tet[c].x(), j + tet[c].y(), k + tet[c].z());
            Tetrahedron(v);
          }
        }
      }
    }
    return std::move(mesh_);
  }

 private:
  int64_t Index(int i, int j, int k) const {
    return i + static_cast<int64_t>(dims_.x()) * (j + static_cast<int64_t>(dims_.y()) * k);
  }
  Eigen::Vector3d Position(int64_t v) const {
    const int64_t i = v % dims_.x(), j = (v / dims_.x()) % dims_.y(),
                  k = v / (static_cast<int64_t>(dims_.x()) * dims_.y());
    return origin_ + h_ * Eigen::Vector3d(i, j, k);
  }
  bool Inside(int64_t v) const { return f_[v] < 0.0; }

  // The surface's vertex on grid edge (a, b), one inside and one outside; shared by the edge.
  int EdgeVertex(int64_t a, int64_t b) {
    if (a > b) std::swap(a, b);
    const int64_t key = a * static_cast<int64_t>(f_.size()) + b;
    auto [it, inserted] = edge_vertex_.try_emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (inserted) {
      // Clamped away from the grid vertices so that no triangle degenerates.
      const double t = std::clamp(f_[a] / (f_[a] - f_[b]), 0.02, 0.98);
      mesh_.vertices.push_back((1 - t) * Position(a) + t * Position(b));
    }
    return it->second;
  }

  // v: a positively oriented tetrahedron's grid vertices.
  void Tetrahedron(const std::array<int64_t, 4>& v) {
    std::array<int, 4> in, out;
    int ni = 0, no = 0;
    for (int c = 0; c < 4; ++c) (Inside(v[c]) ? in[ni++] : out[no++]) = c;
    if (ni == 0 || ni == 4) return;
    // The corners reordered so that the lone corner (or the two inside ones) comes first; the
    // last two are swapped when that order is an odd permutation, keeping the orientation.
    std::array<int, 4> o;
    if (ni == 3) {
      o = {out[0], in[0], in[1], in[2]};
    } else {
      for (int c = 0; c < ni; ++c) o[c] = in[c];
      for (int c = 0; c < no; ++c) o[ni + c] = out[c];
    }
    int inversions = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) inversions += o[a] > o[b];
    if (inversions % 2 == 1) std::swap(o[2], o[3]);
    auto e = [&](int a, int b) { return EdgeVertex(v[o[a]], v[o[b]]); };
    if (ni == 1) {
      // For a positively oriented (a, b, c, d), triangle (ab, ac, ad) faces away from a.
      Add(e(0, 1), e(0, 2), e(0, 3));
    } else if (ni == 3) {
      // The same triangle around the outside corner a, reversed to face toward it.
      Add(e(0, 1), e(0, 3), e(0, 2));
    } else {
      // (a, b, c, d) positively oriented with a, b inside: the quad (ac, ad, bd, bc).
      const int ac = e(0, 2), ad = e(0, 3), bd = e(1, 3), bc = e(1, 2);
      Add(ac, ad, bd);
      Add(ac, bd, bc);
    }
  }
  void Add(int a, int b, int c) { mesh_.triangles.emplace_back(a, b, c); }

  Eigen::Vector3d origin_;
  double h_;
  Eigen::Vector3i dims_;
  const std::vector<double>& f_;
  model::TriangleMesh mesh_;
  std::unordered_map<int64_t, int> edge_vertex_;
};

// The connected piece (by shared vertices) with the most triangles; ties: the one found first.
// The blended tangent planes overshoot at sharp rims (a cylinder's cap edge bulges out by up to
// the blend radius). Vertices between max_bulge_inset and max_bulge outside every primitive are
// moved back to max_bulge_inset outside the nearest one (along the distance's gradient); farther
// vertices are parts the primitives do not cover and stay. Returns how many moved.
int PullInBulges(const std::vector<model::Primitive>& primitives, const ObjectMeshOptions& o,
                 model::TriangleMesh* mesh) {
  if (primitives.empty() || !(o.max_bulge > o.max_bulge_inset)) return 0;
  auto sd = [&](const Eigen::Vector3d& p) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& prim : primitives) d = std::min(d, model::SignedDistance(prim, p));
    return d;
  };
  int moved = 0;
  for (auto& v : mesh->vertices) {
    const double d = sd(v);
    if (!(d > o.max_bulge_inset && d < o.max_bulge)) continue;
    constexpr double kH = 1e-5;
    Eigen::Vector3d g;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[k] = kH;
      g[k] = (sd(v + e) - sd(v - e)) / (2 * kH);
    }
    if (!(g.norm() > 0.5)) continue;  // on a ridge of the distance: leave it
    v -= (d - o.max_bulge_inset) * g.normalized();
    ++moved;
  }
  return moved;
}

model::TriangleMesh LargestPiece(const model::TriangleMesh& mesh, int* pieces) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    const int a = find(t[0]);
    for (int c = 1; c < 3; ++c) {
      const int b = find(t[c]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::unordered_map<int, int> count;
  std::vector<int> order;
  for (const auto& t : mesh.triangles) {
    const int r = find(t[0]);
    if (count[r]++ == 0) order.push_back(r);
  }
  *pieces = static_cast<int>(order.size());
  int best = -1;
  for (int r : order)
    if (best < 0 || count[r] > count[best]) best = r;
  model::TriangleMesh out;
  std::vector<int> remap(mesh.vertices.size(), -1);
  for (const auto& t : mesh.triangles) {
    if (find(t[0]) != best) continue;
    Eigen::Vector3i n;
    for (int c = 0; c < 3; ++c) {
      if (remap[t[c]] < 0) {
        remap[t[c]] = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[t[c]]);
      }
      n[c] = remap[t[c]];
    }
    out.triangles.push_back(n);
  }
  return out;
}

ObjectMeshResult Fallback(const std::vector<model::Primitive>& primitives,
                          const ObjectMeshOptions& options, const std::string& why,
                          ObjectMeshResult r) {
  model::SceneObject object;
  object.primitives = primitives;
  r.mesh_C = model::PrimitivesMesh(object, options.fallback_segments);
  r.reconstructed = false;
  r.volume = r.mesh_C.empty() ? 0.0 : model::SignedVolume(r.mesh_C);
  r.message = why + "; fell back to the tessellated primitives (" +
              std::to_string(primitives.size()) + " primitives, " +
              std::to_string(r.mesh_C.triangles.size()) + " triangles)";
  return r;
}

}  // namespace
}  // namespace internal

bool ObjectMeshOptions::IsValid(std::string* error) const {
  using internal::Bad;
  auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  auto nonneg = [](double x) { return std::isfinite(x) && x >= 0; };
  std::string e;
  if (!positive(cell_size)) {
    e = Bad("cell_size", cell_size, "finite and > 0");
  } else if (max_grid_vertices < 1000) {
    e = Bad("max_grid_vertices", max_grid_vertices, ">= 1000");
  } else if (!nonneg(blend_radius)) {
    e = Bad("blend_radius", blend_radius, "finite and >= 0");
  } else if (!nonneg(smoothing)) {
    e = Bad("smoothing", smoothing, "finite and >= 0");
  } else if (!positive(max_mirror_distance)) {
    e = Bad("max_mirror_distance", max_mirror_distance, "finite and > 0");
  } else if (!nonneg(fill_spacing)) {
    e = Bad("fill_spacing", fill_spacing, "finite and >= 0");
  } else if (!positive(fill_radius)) {
    e = Bad("fill_radius", fill_radius, "finite and > 0");
  } else if (min_points < 1) {
    e = Bad("min_points", min_points, ">= 1");
  } else if (!std::isfinite(max_bulge) || !std::isfinite(max_bulge_inset) || max_bulge_inset < 0 ||
             max_bulge < 0) {
    e = Bad("max_bulge", max_bulge, "finite and >= 0, as max_bulge_inset");
  } else if (fallback_segments < 8) {
    e = Bad("fallback_segments", fallback_segments, ">= 8");
  } else if (!(std::isfinite(simplify_error) && simplify_error >= 0)) {
    e = Bad("simplify_error", simplify_error, "finite and >= 0");
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

ObjectMeshResult BuildObjectMesh(const PointCloud& cluster_C,
                                 const std::vector<model::Primitive>& primitives_C,
                                 const std::optional<Eigen::Vector4d>& support_plane_C,
                                 const ObjectMeshOptions& options) {
  using internal::Oriented;
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (!cluster_C.empty() && cluster_C.normals.size() != cluster_C.size()) {
    throw std::invalid_argument("BuildObjectMesh: cluster_C needs one normal per point; got " +
                                std::to_string(cluster_C.normals.size()) + " normals for " +
                                std::to_string(cluster_C.size()) + " points");
  }
  if (support_plane_C) {
    const Eigen::Vector4d& pl = *support_plane_C;
    if (!pl.allFinite() || std::abs(pl.head<3>().norm() - 1.0) > 1e-6) {
      std::ostringstream os;
      os << "BuildObjectMesh: support_plane_C must be finite with a unit normal; got ["
         << pl.transpose() << "]";
      throw std::invalid_argument(os.str());
    }
  }
  auto height = [&](const Eigen::Vector3d& p) {
    return support_plane_C ? support_plane_C->head<3>().dot(p) + (*support_plane_C)[3]
                           : std::numeric_limits<double>::infinity();
  };
  // Inside another primitive than `skip` by more than `depth`.
  auto inside_other = [&](const Eigen::Vector3d& p, int skip, double depth) {
    for (size_t k = 0; k < primitives_C.size(); ++k) {
      if (static_cast<int>(k) != skip && model::SignedDistance(primitives_C[k], p) < -depth) {
        return true;
      }
    }
    return false;
  };

  ObjectMeshResult r;
  std::vector<Oriented> pts;
  for (size_t i = 0; i < cluster_C.size(); ++i) {
    const Eigen::Vector3d p = cluster_C.points[i].cast<double>();
    const Eigen::Vector3d n = cluster_C.normals[i].cast<double>();
    // Below the support, or without a usable normal: not part of the surface.
    if (height(p) < 0.0 || !p.allFinite() || !n.allFinite() || n.norm() < 0.5) continue;
    pts.push_back({p, n.normalized()});
  }
  r.cloud_points = static_cast<int>(pts.size());
  if (r.cloud_points < options.min_points) {
    return internal::Fallback(primitives_C, options,
                              std::to_string(r.cloud_points) +
                                  " cloud points above the support < " +
                                  std::to_string(options.min_points),
                              r);
  }

  const double h0 = options.cell_size;
  // Added points deeper than this (in cells) inside another primitive are inside the union: their
  // planes would carve a false inner surface.
  constexpr double kInsideDepth = 0.25;
  // A reconstruction enclosing less than this fraction of the primitives' volume is taken as
  // failed.
  constexpr double kMinVolumeFraction = 0.5;
  // 1. Mirror images through the nearest primitive's symmetry.
  if (options.mirror && !primitives_C.empty()) {
    const size_t n = pts.size();
    for (size_t i = 0; i < n; ++i) {
      int best = -1;
      double best_d = options.max_mirror_distance;
      for (size_t k = 0; k < primitives_C.size(); ++k) {
        const double d = std::abs(model::SignedDistance(primitives_C[k], pts[i].p));
        if (d <= best_d) best_d = d, best = static_cast<int>(k);
      }
      if (best < 0) continue;
      Oriented m = internal::Mirror(primitives_C[best], pts[i]);
      // An image a little below the support (the mirror of a top edge) is put on it.
      const double below = height(m.p);
      if (below < -options.max_mirror_distance) continue;
      if (below < 0.0) m.p -= below * support_plane_C->head<3>();
      if (inside_other(m.p, best, kInsideDepth * h0)) continue;
      pts.push_back(m);
      ++r.mirrored_points;
    }
  }
  // 2. Samples of the primitives where no point is near (and their cross-section with the support,
  // where a primitive reaches below it).
  if (options.fill_spacing > 0 && !primitives_C.empty()) {
    const internal::Tree tree(pts);
    std::vector<int> idx;
    std::vector<float> d2;
    std::vector<Oriented> fill;
    const double r2 = options.fill_radius * options.fill_radius;
    auto covered = [&](const Eigen::Vector3d& p) {
      return tree.Nearest(p, 1, &idx, &d2) > 0 && d2[0] < r2;
    };
    for (size_t k = 0; k < primitives_C.size(); ++k) {
      const auto& prim = primitives_C[k];
      for (const Oriented& s : internal::SampleSurface(prim.shape, options.fill_spacing)) {
        const Oriented q{prim.X_WP * s.p, prim.X_WP.linear() * s.n};
        if (height(q.p) < -kInsideDepth * h0 ||
            inside_other(q.p, static_cast<int>(k), kInsideDepth * h0)) {
          continue;
        }
        if (!covered(q.p)) fill.push_back(q);
      }
    }
    if (support_plane_C) {
      // The footprint: a grid on the plane over the primitives' bounds, kept where inside one.
      const Eigen::Vector3d n = support_plane_C->head<3>();
      const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
      for (const auto& prim : primitives_C) {
        const Eigen::Vector3d c = prim.X_WP.translation();
        const double br = model::BoundingRadius(prim.shape);
        if (std::abs(height(c)) > br) continue;
        const Eigen::Vector3d c0 = c - height(c) * n;
        const double s = options.fill_spacing;
        for (double a = -br; a <= br; a += s) {
          for (double b = -br; b <= br; b += s) {
            const Eigen::Vector3d p = c0 + a * u + b * v;
            // Inside just above the plane: a face resting on it counts.
            if (model::SignedDistance(prim, p + 0.5 * h0 * n) >= 0.0 || covered(p)) continue;
            fill.push_back({p, -n});
          }
        }
      }
    }
    r.filled_points = static_cast<int>(fill.size());
    pts.insert(pts.end(), fill.begin(), fill.end());
  }

  // 3. The implicit function on a grid over the completed points' bounds: near the points a
  // Gaussian-weighted blend of their planes n·(x − p) (splatted point by point), elsewhere the
  // side of that band the vertex is on (outside when connected to the grid's boundary).
  Eigen::AlignedBox3d bounds;
  for (const auto& q : pts) bounds.extend(q.p);
  double h = h0;
  const double radius_factor = options.blend_radius > 0
                                   ? options.blend_radius / h0
                                   : std::max(2.0, options.fill_radius / h0 + 1.0);
  const double sigma_factor = options.smoothing > 0 ? options.smoothing / h0 : 1.5;
  Eigen::Vector3i dims;
  Eigen::Vector3d origin;
  for (;;) {
    const double margin = (radius_factor + 2.0) * h;
    origin = bounds.min() - Eigen::Vector3d::Constant(margin);
    const Eigen::Vector3d ext = bounds.sizes() + Eigen::Vector3d::Constant(2 * margin);
    dims = (ext / h).array().ceil().cast<int>() + 1;
    if (static_cast<double>(dims.x()) * dims.y() * dims.z() <= options.max_grid_vertices) break;
    h *= 1.1;
  }
  r.cell_size = h;
  const double sigma2 = std::pow(sigma_factor * h, 2), radius = radius_factor * h;
  const int64_t sx = 1, sy = dims.x(), sz = static_cast<int64_t>(dims.x()) * dims.y();
  const int64_t nv = sz * dims.z();
  std::vector<double> num(nv, 0.0), den(nv, 0.0);
  for (const auto& q : pts) {
    const Eigen::Vector3d g = (q.p - origin) / h;
    const Eigen::Vector3i lo = (g.array() - radius / h).ceil().cast<int>().max(1);
    const Eigen::Vector3i hi = (g.array() + radius / h).floor().cast<int>().min(dims.array() - 2);
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3d p = origin + h * Eigen::Vector3d(x, y, z);
          const double d2 = (p - q.p).squaredNorm();
          if (d2 > radius * radius) continue;
          const double w = std::exp(-d2 / sigma2);
          const int64_t v = x * sx + y * sy + z * sz;
          num[v] += w * q.n.dot(p - q.p);
          den[v] += w;
        }
      }
    }
  }
  // Outside: the vertices off the band reached from the boundary; the rest of them are inside.
  std::vector<double> f(nv, -h);
  std::vector<int64_t> queue;
  auto reach = [&](int64_t v) {
    if (den[v] > 0 || f[v] > 0) return;
    f[v] = h;
    queue.push_back(v);
  };
  for (int z = 0; z < dims.z(); ++z)
    for (int y = 0; y < dims.y(); ++y)
      for (int x = 0; x < dims.x(); ++x)
        if (x == 0 || y == 0 || z == 0 || x == dims.x() - 1 || y == dims.y() - 1 ||
            z == dims.z() - 1) {
          reach(x * sx + y * sy + z * sz);
        }
  for (size_t head = 0; head < queue.size(); ++head) {
    const int64_t v = queue[head];
    const int x = static_cast<int>(v % sy), y = static_cast<int>((v / sy) % dims.y()),
              z = static_cast<int>(v / sz);
    if (x > 0) reach(v - sx);
    if (x + 1 < dims.x()) reach(v + sx);
    if (y > 0) reach(v - sy);
    if (y + 1 < dims.y()) reach(v + sy);
    if (z > 0) reach(v - sz);
    if (z + 1 < dims.z()) reach(v + sz);
  }
  for (int64_t v = 0; v < nv; ++v) {
    if (den[v] > 0) f[v] = num[v] / den[v];
  }
  if (support_plane_C) {
    for (int64_t v = 0; v < nv; ++v) {
      const Eigen::Vector3d p =
          origin + h * Eigen::Vector3d(static_cast<double>(v % sy),
                                       static_cast<double>((v / sy) % dims.y()),
                                       static_cast<double>(v / sz));
      f[v] = std::max(f[v], -height(p));
    }
  }

  // 4. The zero set, its largest piece, and the checks.
  internal::MarchingTetrahedra mt(origin, h, dims, f);
  const model::TriangleMesh raw = mt.Extract();
  int pieces = 0;
  model::TriangleMesh mesh = internal::LargestPiece(raw, &pieces);
  const int pulled = internal::PullInBulges(primitives_C, options, &mesh);
  std::ostringstream os;
  os << r.cloud_points << " cloud + " << r.mirrored_points << " mirrored + " << r.filled_points
     << " filled points; grid " << dims.x() << "x" << dims.y() << "x" << dims.z() << " of "
     << h * 1e3 << " mm";
  if (mesh.empty()) return internal::Fallback(primitives_C, options, os.str() + ": no surface", r);
  const model::MeshTopology topo = model::AnalyzeTopology(mesh);
  const double volume = model::SignedVolume(mesh);
  if (!topo.closed() || !(volume > 0)) {
    os << ": the surface is not closed and outward (" << topo.ToString() << ", volume " << volume
       << " m^3)";
    return internal::Fallback(primitives_C, options, os.str(), r);
  }
  double primitives_volume = 0;
  for (const auto& prim : primitives_C) primitives_volume += model::Volume(prim);
  if (volume < kMinVolumeFraction * primitives_volume) {
    os << ": the surface encloses " << volume * 1e6 << " cm^3, less than "
       << kMinVolumeFraction * 100 << "% of the primitives' " << primitives_volume * 1e6
       << " cm^3 (a hole in the points let the outside in)";
    return internal::Fallback(primitives_C, options, os.str(), r);
  }
  const size_t extracted = mesh.triangles.size();
  std::string kept_whole;  // why the simplification kept the surface as extracted, if it did
  if (options.simplify_error > 0) {
    model::SimplifyOptions simplify;
    simplify.max_error = options.simplify_error;
    model::SimplifyResult simplified = model::SimplifyMesh(mesh, simplify);
    if (simplified.collapses == 0) kept_whole = simplified.message;
    mesh = std::move(simplified.mesh);
  }
  r.mesh_C = std::move(mesh);
  r.reconstructed = true;
  r.volume = model::SignedVolume(r.mesh_C);
  os << " -> " << r.mesh_C.vertices.size() << " vertices, " << r.mesh_C.triangles.size()
     << " triangles";
  if (r.mesh_C.triangles.size() != extracted) {
    os << " (of " << extracted << ", simplified within " << options.simplify_error * 1e3 << " mm)";
  }
  os << ", volume " << r.volume * 1e6 << " cm^3";
  if (!kept_whole.empty()) os << " (" << kept_whole << ")";
  if (pieces > 1) os << " (largest of " << pieces << " pieces)";
  if (pulled > 0) os << "; " << pulled << " vertices of rim bulges pulled in";
  r.message = os.str();
  return r;
}

}  // namespace perception
