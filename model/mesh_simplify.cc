#include "model/mesh_simplify.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "model/mesh_properties.h"

namespace model {

bool SimplifyOptions::IsValid(std::string* error) const {
  std::string e;
  if (!std::isfinite(max_error)) {
    e = "max_error must be finite; got " + std::to_string(max_error);
  } else if (!(max_normal_turn > 0 && max_normal_turn <= M_PI / 2)) {
    e = "max_normal_turn must be in (0, pi / 2]; got " + std::to_string(max_normal_turn);
  } else if (!(min_angle >= 0 && min_angle < M_PI / 3)) {
    e = "min_angle must be in [0, pi / 3); got " + std::to_string(min_angle);
  }
  if (error != nullptr) *error = e.empty() ? "" : "SimplifyOptions: " + e;
  return e.empty();
}

namespace internal {
namespace {

// A candidate collapse of the edge (u, v), valid while both ends keep their stamps (small: the
// buckets hold several per edge).
struct Collapse {
  double cost;
  int u, v;
  int stamp_u, stamp_v;
};

// Where an edge collapses to, and the quadric error there.
struct Target {
  double cost;
  Eigen::Vector3d p;
};

// Cheapest first; ties by vertex index.
bool Cheaper(const Collapse& a, const Collapse& b) {
  if (a.cost != b.cost) return a.cost < b.cost;
  if (a.u != b.u) return a.u < b.u;
  return a.v < b.v;
}

// The collapses wait in buckets of their error (as a distance, kBuckets between 0 and the
// bound), each sorted when its turn comes: nearly the order of a heap, without a heap's cache
// misses (a binary heap's pops miss the cache at every level on a 42k-triangle mesh).
constexpr int kBuckets = 1024;

// Twice the smallest area a kept triangle may have: AnalyzeTopology's degenerate area, 1e-14 m^2,
// with a margin, so that no collapse leaves a triangle that makes the result not closed.
constexpr double kMinDoubleArea = 4e-14;

double Error(const Eigen::Matrix4d& Q, const Eigen::Vector3d& p) {
  const Eigen::Vector4d h(p.x(), p.y(), p.z(), 1.0);
  return std::max(0.0, h.dot(Q * h));
}

// Cosine of the smallest angle of triangle (a, b, c): the largest of its three angles' cosines.
double MaxCornerCosine(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c) {
  auto corner = [](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
    const Eigen::Vector3d x = q - p, y = r - p;
    const double n = x.norm() * y.norm();
    return n > 0 ? x.dot(y) / n : 1.0;
  };
  return std::max({corner(a, b, c), corner(b, c, a), corner(c, a, b)});
}

// Whether a corner of triangle (a, b, c) has a cosine above `cosine` (> 0): its angle is smaller.
// No square roots: this runs for every triangle around every collapse tried.
bool HasCornerBelow(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                    double cosine) {
  const Eigen::Vector3d ab = b - a, bc = c - b, ca = a - c;
  const double k = cosine * cosine;
  const double lab = ab.squaredNorm(), lbc = bc.squaredNorm(), lca = ca.squaredNorm();
  auto below = [k](double d, double l1, double l2) { return d > 0 && d * d > k * l1 * l2; };
  return below(-ca.dot(ab), lca, lab) || below(-ab.dot(bc), lab, lbc) ||
         below(-bc.dot(ca), lbc, lca) || lab == 0 || lbc == 0 || lca == 0;
}

class Simplifier {
 public:
  Simplifier(const TriangleMesh& mesh, const SimplifyOptions& o)
      : o_(o),
        pos_(mesh.vertices),
        tri_(mesh.triangles),
        face_alive_(mesh.triangles.size(), 1),
        vertex_alive_(mesh.vertices.size(), 1),
        stamp_(mesh.vertices.size(), 0),
        faces_of_(mesh.vertices.size()),
        Q_(mesh.vertices.size(), Eigen::Matrix4d::Zero()) {
    for (int f = 0; f < static_cast<int>(tri_.size()); ++f) {
      const Eigen::Vector3i& t = tri_[f];
      const Eigen::Vector3d n = (pos_[t[1]] - pos_[t[0]]).cross(pos_[t[2]] - pos_[t[0]]);
      const double len = n.norm();
      Eigen::Vector4d plane = Eigen::Vector4d::Zero();
      if (len > 0) {
        plane.head<3>() = n / len;
        plane[3] = -plane.head<3>().dot(pos_[t[0]]);
      }
      const Eigen::Matrix4d K = plane * plane.transpose();
      for (int k = 0; k < 3; ++k) {
        faces_of_[t[k]].push_back(f);
        Q_[t[k]] += K;
      }
    }
    alive_faces_ = static_cast<int>(tri_.size());
    for (const auto& t : tri_) {
      for (int k = 0; k < 3; ++k) {
        if (t[k] < t[(k + 1) % 3]) Push(t[k], t[(k + 1) % 3]);
      }
    }
  }

  SimplifyResult Run() {
    SimplifyResult r;
    std::vector<Collapse> batch;
    for (current_ = 0; current_ < kBuckets && alive_faces_ > 4; ++current_) {
      // A collapse next to one of this batch that lands in this bucket joins the next batch.
      while (!buckets_[current_].empty() && alive_faces_ > 4) {
        batch.swap(buckets_[current_]);
        buckets_[current_].clear();
        std::sort(batch.begin(), batch.end(), Cheaper);
        for (const Collapse& c : batch) {
          if (alive_faces_ <= 4) break;
          if (!vertex_alive_[c.u] || !vertex_alive_[c.v] || stamp_[c.u] != c.stamp_u ||
              stamp_[c.v] != c.stamp_v) {
            continue;  // an end has moved since
          }
          const Eigen::Vector3d target = Best(c.u, c.v).p;
          if (!Allowed(c, target)) continue;
          Apply(c, target);
          ++r.collapses;
          r.max_error = std::max(r.max_error, std::sqrt(c.cost));
        }
        batch.clear();
      }
    }
    std::vector<int> index(pos_.size(), -1);
    for (size_t v = 0; v < pos_.size(); ++v) {
      if (!vertex_alive_[v]) continue;
      index[v] = static_cast<int>(r.mesh.vertices.size());
      r.mesh.vertices.push_back(pos_[v]);
    }
    for (size_t f = 0; f < tri_.size(); ++f) {
      if (!face_alive_[f]) continue;
      const Eigen::Vector3i& t = tri_[f];
      r.mesh.triangles.emplace_back(index[t[0]], index[t[1]], index[t[2]]);
    }
    return r;
  }

 private:
  // The live faces around v (its list also holds faces that died since).
  template <class F>
  void ForFaces(int v, F&& f) const {
    for (int face : faces_of_[v]) {
      if (face_alive_[face]) f(face);
    }
  }

  // The vertices that share a live face with v, sorted, into *out (a buffer kept between calls:
  // this runs twice for every collapse tried).
  void Neighbours(int v, std::vector<int>* out) const {
    out->clear();
    ForFaces(v, [&](int f) {
      for (int k = 0; k < 3; ++k) {
        if (tri_[f][k] != v) out->push_back(tri_[f][k]);
      }
    });
    std::sort(out->begin(), out->end());
    out->erase(std::unique(out->begin(), out->end()), out->end());
  }

  void Push(int u, int v) {
    if (u > v) std::swap(u, v);
    const double cost = Best(u, v).cost;
    if (cost > limit_) return;  // never collapsed
    const int b =
        std::clamp(static_cast<int>(std::sqrt(cost / limit_) * kBuckets), current_, kBuckets - 1);
    buckets_[b].push_back({cost, u, v, stamp_[u], stamp_[v]});
  }

  // The best of the two ends and the midpoint under the sum of both ends' quadrics. (The
  // quadric's own minimum is not tried: on the near-flat patches of a reconstruction it is ill
  // conditioned, and the three points keep every vertex on the original surface's planes' side.)
  Target Best(int u, int v) const {
    const Eigen::Matrix4d Q = Q_[u] + Q_[v];
    Target best{Error(Q, pos_[u]), pos_[u]};
    for (const Eigen::Vector3d& p : {pos_[v], Eigen::Vector3d((pos_[u] + pos_[v]) / 2)}) {
      const double e = Error(Q, p);
      if (e < best.cost) best = {e, p};
    }
    return best;
  }

  bool Allowed(const Collapse& c, const Eigen::Vector3d& target) const {
    // The link condition: the ends' common neighbours are exactly the two opposite vertices of
    // the two faces on the edge, or the collapse pinches the surface.
    int shared_faces = 0;
    ForFaces(c.u, [&](int f) {
      const Eigen::Vector3i& t = tri_[f];
      if (t[0] == c.v || t[1] == c.v || t[2] == c.v) ++shared_faces;
    });
    if (shared_faces != 2) return false;
    Neighbours(c.u, &around_u_);
    Neighbours(c.v, &around_v_);
    int common = 0, shared[2] = {-1, -1};
    for (size_t i = 0, j = 0; i < around_u_.size() && j < around_v_.size();) {
      if (around_u_[i] < around_v_[j]) {
        ++i;
      } else if (around_v_[j] < around_u_[i]) {
        ++j;
      } else {
        if (common < 2) shared[common] = around_u_[i];
        ++common, ++i, ++j;
      }
    }
    if (common != 2) return false;
    // And no edge is in both ends' links: with faces (u, a, b) and (v, a, b) (a tetrahedron, or
    // a piece of one) the collapse would leave two faces on the same three vertices.
    auto has_face_with_both = [&](int end) {
      bool found = false;
      ForFaces(end, [&](int f) {
        int n = 0;
        for (int k = 0; k < 3; ++k) n += tri_[f][k] == shared[0] || tri_[f][k] == shared[1];
        found = found || n == 2;
      });
      return found;
    };
    if (has_face_with_both(c.u) && has_face_with_both(c.v)) return false;
    // No face turned too far, flipped or made a sliver.
    const double min_cos = std::cos(o_.max_normal_turn);
    const double sliver_cos = std::cos(o_.min_angle);
    bool ok = true;
    for (int end : {c.u, c.v}) {
      ForFaces(end, [&](int f) {
        if (!ok) return;
        const Eigen::Vector3i& t = tri_[f];
        bool both = false;
        Eigen::Vector3d p[3], q[3];
        for (int k = 0; k < 3; ++k) {
          if (t[k] == (end == c.u ? c.v : c.u)) both = true;
          p[k] = pos_[t[k]];
          q[k] = (t[k] == c.u || t[k] == c.v) ? target : p[k];
        }
        if (both) return;  // one of the two faces the collapse removes
        const Eigen::Vector3d n_old = (p[1] - p[0]).cross(p[2] - p[0]);
        const Eigen::Vector3d n_new = (q[1] - q[0]).cross(q[2] - q[0]);
        const double a_old = n_old.norm(), a_new = n_new.norm();
        if (!(a_new > kMinDoubleArea) ||
            (a_old > 0 && n_new.dot(n_old) < min_cos * a_new * a_old)) {
          ok = false;
          return;
        }
        if (HasCornerBelow(q[0], q[1], q[2], sliver_cos)) {
          ok = MaxCornerCosine(q[0], q[1], q[2]) <= MaxCornerCosine(p[0], p[1], p[2]);
        }
      });
    }
    return ok;
  }

  void Apply(const Collapse& c, const Eigen::Vector3d& target) {
    const int u = c.u, v = c.v;
    ForFaces(u, [&](int f) {
      const Eigen::Vector3i& t = tri_[f];
      if (t[0] == v || t[1] == v || t[2] == v) {
        face_alive_[f] = false;
        --alive_faces_;
      }
    });
    ForFaces(v, [&](int f) {
      for (int k = 0; k < 3; ++k) {
        if (tri_[f][k] == v) tri_[f][k] = u;
      }
      faces_of_[u].push_back(f);
    });
    std::vector<int>& fu = faces_of_[u];
    fu.erase(std::remove_if(fu.begin(), fu.end(), [&](int f) { return !face_alive_[f]; }),
             fu.end());
    faces_of_[v].clear();
    vertex_alive_[v] = false;
    pos_[u] = target;
    Q_[u] += Q_[v];
    ++stamp_[u];
    Neighbours(u, &around_u_);
    for (int w : around_u_) Push(u, w);
  }

  const SimplifyOptions& o_;
  std::vector<Eigen::Vector3d> pos_;
  std::vector<Eigen::Vector3i> tri_;
  std::vector<char> face_alive_, vertex_alive_;  // char, not bool: read on every step
  std::vector<int> stamp_;
  std::vector<std::vector<int>> faces_of_;
  std::vector<Eigen::Matrix4d> Q_;
  double limit_ = o_.max_error * o_.max_error;
  int alive_faces_ = 0;
  std::vector<std::vector<Collapse>> buckets_ = std::vector<std::vector<Collapse>>(kBuckets);
  int current_ = 0;                               // the bucket being collapsed
  mutable std::vector<int> around_u_, around_v_;  // Neighbours' buffers
};

}  // namespace
}  // namespace internal

SimplifyResult SimplifyMesh(const TriangleMesh& mesh, const SimplifyOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  mesh.Validate("SimplifyMesh");
  SimplifyResult r;
  std::ostringstream os;
  if (!(options.max_error > 0)) {
    r.mesh = mesh;
    r.message = "not simplified (max_error 0)";
    return r;
  }
  r = internal::Simplifier(mesh, options).Run();  // reads vertices and triangles: no colours
  // A closed mesh's Euler characteristic: V - E + F with E = 3F / 2.
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const auto& t : mesh.triangles) used[t[0]] = used[t[1]] = used[t[2]] = true;
  const int euler = static_cast<int>(std::count(used.begin(), used.end(), true)) -
                    static_cast<int>(mesh.triangles.size()) / 2;
  const MeshTopology after = AnalyzeTopology(r.mesh);
  if (!after.closed() || after.euler_characteristic() != euler) {
    // A closed input stays closed and of its genus (the link condition); any other is kept.
    os << "not simplified: the mesh is not closed and oriented, or the collapses gave "
       << after.ToString();
    r = SimplifyResult{};
    r.mesh = mesh;
    r.message = os.str();
    return r;
  }
  os << mesh.triangles.size() << " -> " << r.mesh.triangles.size() << " triangles (" << r.collapses
     << " collapses, largest error " << r.max_error * 1e3 << " mm)";
  r.message = os.str();
  return r;
}

}  // namespace model
