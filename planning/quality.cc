#include "planning/quality.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace planning {
namespace internal {
namespace {

using WrenchMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// All tolerances are relative to the largest wrench norm ("scale", ~1 since
// forces have unit normal components). The origin counts as strictly inside
// only when it is farther than this from the boundary: far above round-off
// (~1e-15), far below any grasp that matters.
constexpr double kBoundaryTol = 1e-12;
// The expanding polytope stops when the support along a facet normal exceeds
// the facet's offset by at most this; epsilon is then exact to within it
// (docs/quality.md).
constexpr double kConvergeTol = 1e-13;
// A point sees a facet when it is beyond its hyperplane by more than this.
constexpr double kVisibleTol = 1e-13;
// Wrenches whose affine hull has a direction thinner than this span a subspace.
constexpr double kRankTol = 1e-10;
// Contacts closer than this (relative to rho, and in normal) are one contact.
constexpr double kMergeTol = 1e-12;
// Barycentric weights below this are zero in the minimum-norm-point search.
constexpr double kWeightTol = 1e-12;
// HasForceClosure() answers "closure" early once the expanding polytope's
// nearest facet is farther than this from the origin: a thousand times the
// boundary tolerance, so that round-off (~1e-15) in the facets' offsets can
// never carry a grasp whose converged epsilon is <= kBoundaryTol across it.
constexpr double kHoldsMargin = 1e-9;

// 17 significant digits, as an ostream with precision(17) prints a double
// (both are printf's "%.17g"), without the stream's cost: the reasons of
// no-closure results are made on the planner's hot path.
std::string Num(double v) {
  char text[32];
  const int n = std::snprintf(text, sizeof text, "%.17g", v);
  return std::string(text, static_cast<size_t>(n));
}

template <typename Derived>
std::string Vec(const Eigen::MatrixBase<Derived>& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) out += ", ";
    out += Num(v[i]);
  }
  out += "]";
  return out;
}

bool IsFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Empty when every contact is usable, else why not.
std::string CheckContacts(const std::vector<Contact>& contacts) {
  if (contacts.size() < 2) {
    return "fewer than 2 contacts (" + std::to_string(contacts.size()) + ")";
  }
  for (size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    if (IsFinite(c.p_W) && IsFinite(c.nhat_W) && c.nhat_W.norm() > 1e-12 &&
        std::isfinite(c.friction) && c.friction >= 0) {
      continue;  // usable: no text to make
    }
    const std::string head = "contact " + std::to_string(i) + ": ";
    if (!IsFinite(c.p_W)) return head + "position is not finite: " + Vec(c.p_W);
    if (!IsFinite(c.nhat_W))
      return head + "normal is not finite: " + Vec(c.nhat_W);
    if (!(c.nhat_W.norm() > 1e-12))
      return head + "normal is zero: " + Vec(c.nhat_W);
    if (!std::isfinite(c.friction) || c.friction < 0) {
      return head + "friction must be finite and >= 0; got " + Num(c.friction);
    }
  }
  return "";
}

struct Frame {
  Eigen::Vector3d center;
  double rho = 0;
  std::string reason;  // non-empty: no usable torque scale
};

Frame ResolveFrame(const std::vector<Contact>& contacts,
                   const QualityOptions& options) {
  Frame frame;
  if (options.center) {
    frame.center = *options.center;
  } else {
    frame.center.setZero();
    for (const Contact& c : contacts) frame.center += c.p_W;
    frame.center /= static_cast<double>(contacts.size());
  }
  if (options.torque_scale) {
    frame.rho = *options.torque_scale;
  } else {
    for (const Contact& c : contacts)
      frame.rho = std::max(frame.rho, (c.p_W - frame.center).norm());
    if (!(frame.rho > 0))
      frame.reason = "all contacts are at the torque reference point";
  }
  return frame;
}

// The wrenches of checked contacts, one column each. With `merge`, contacts
// that coincide (point within kMergeTol * rho, same normal and tangents) become
// one with the largest friction, whose cone contains the others', and a
// frictionless contact gives one wrench instead of m equal ones.
WrenchMatrix BuildWrenches(const std::vector<Contact>& contacts, int edges,
                           const Frame& frame, bool merge,
                           int* distinct_contacts) {
  struct Cone {
    Eigen::Vector3d p, n, t1, t2;
    double mu;
  };
  std::vector<Cone> cones;
  cones.reserve(contacts.size());
  for (const Contact& c : contacts) {
    Cone k{c.p_W, c.nhat_W.normalized(), {}, {}, c.friction};
    FrictionTangents(k.n, &k.t1, &k.t2);
    bool merged = false;
    if (merge) {
      for (Cone& o : cones) {
        if ((o.p - k.p).norm() <= kMergeTol * frame.rho &&
            (o.n - k.n).norm() <= kMergeTol &&
            (o.t1 - k.t1).norm() <= kMergeTol) {
          o.mu = std::max(o.mu, k.mu);
          merged = true;
          break;
        }
      }
    }
    if (!merged) cones.push_back(k);
  }
  if (distinct_contacts) *distinct_contacts = static_cast<int>(cones.size());
  int count = 0;
  for (const Cone& k : cones) count += (merge && k.mu == 0) ? 1 : edges;
  WrenchMatrix W(6, count);
  // The edge angles' cosines and sines, the same for every contact.
  std::vector<double> cos_th(edges), sin_th(edges);
  for (int j = 0; j < edges; ++j) {
    const double th = 2.0 * M_PI * j / edges;
    cos_th[j] = std::cos(th);
    sin_th[j] = std::sin(th);
  }
  int col = 0;
  for (const Cone& k : cones) {
    const Eigen::Vector3d r = (k.p - frame.center) / frame.rho;
    const int m = (merge && k.mu == 0) ? 1 : edges;
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3d f =
          k.n + k.mu * (cos_th[j] * k.t1 + sin_th[j] * k.t2);
      W.col(col).head<3>() = f;
      W.col(col).tail<3>() = r.cross(f);
      ++col;
    }
  }
  return W;
}

// Andrew's monotone chain: the corners of the convex hull of `q` (indices into
// it), points on its edges and repeated points left out. Its one predicate is
// the sign of a 2x2 cross product; a point dropped by round-off is within an
// ulp of the hull, far inside the reduction's 1e-12 tolerance. (qhull's 2-D
// hull would need a qhT, a message stream and an error jump per patch.)
std::vector<int> HullCorners2d(const std::vector<Eigen::Vector2d>& q) {
  const int n = static_cast<int>(q.size());
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&q](int a, int b) {
    if (q[a].x() != q[b].x()) return q[a].x() < q[b].x();
    if (q[a].y() != q[b].y()) return q[a].y() < q[b].y();
    return a < b;
  });
  if (n < 3) return order;
  const auto turn = [&q](int o, int a, int b) {
    const Eigen::Vector2d u = q[a] - q[o], v = q[b] - q[o];
    return u.x() * v.y() - u.y() * v.x();
  };
  std::vector<int> hull(2 * n);
  int k = 0;
  for (int i = 0; i < n; ++i) {  // lower chain
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], order[i]) <= 0) --k;
    hull[k++] = order[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {  // upper chain
    while (k >= lower && turn(hull[k - 2], hull[k - 1], order[i]) <= 0) --k;
    hull[k++] = order[i];
  }
  hull.resize(std::max(1, k - 1));  // the last point repeats the first
  return hull;
}

// ----------------------------------------------------------------------------------------------
// qhull (reentrant). qh_new_qhull() catches errors itself through qh->errexit;
// the volume step sets up its own setjmp. No C++ object with a destructor lives
// in RunQhull, so qhull's longjmp skips none.

struct HullOut {
  int exitcode = 0;
  std::string message;  // qhull's error text
  double min_distance = 0;
  Wrench normal = Wrench::Zero();
  double volume = 0;
  int facets = 0;
  // Where the ray from the origin along `ray` leaves the hull (RayExit()), when asked.
  double ray_exit = 0;
};

// The largest s with s * dir on the inner side of every facet (normal . x <= d), for an origin
// inside: the smallest d / (normal . dir) over the facets the ray goes toward.
double RayExitOf(double d, double along, double best) {
  return along > 0 ? std::min(best, d / along) : best;
}

int RunQhull(qhT* qh, int n, coordT* coords, char* command, FILE* err, bool want_volume,
             double* min_distance, double* normal, double* volume, int* facets, const Wrench* ray,
             double* ray_exit) {
  int exitcode = qh_new_qhull(qh, 6, n, coords, False, command, nullptr, err);
  if (exitcode != 0) return exitcode;
  double best = HUGE_VAL;
  double exit = HUGE_VAL;
  int count = 0;
  facetT* facet;
  FORALLfacets {
    ++count;
    // qhull's facet hyperplane: normal . x + offset = 0, normal outward,
    // interior < 0.
    if (-facet->offset < best) {
      best = -facet->offset;
      for (int k = 0; k < 6; ++k) normal[k] = facet->normal[k];
    }
    if (ray) {
      double along = 0;
      for (int k = 0; k < 6; ++k) along += facet->normal[k] * (*ray)[k];
      exit = RayExitOf(-facet->offset, along, exit);
    }
  }
  if (ray) *ray_exit = exit;
  *min_distance = best;
  *facets = count;
  if (want_volume) {
    exitcode = setjmp(qh->errexit);
    if (exitcode == 0) {
      qh->NOerrexit = False;
      qh_getarea(qh, qh->facet_list);
      *volume = qh->totvol;
    }
    qh->NOerrexit = True;
  }
  return exitcode;
}

// The first line of qhull's error text that names an error, else its first
// line.
std::string QhullMessage(const std::string& text, int exitcode) {
  std::istringstream is(text);
  std::string line, first;
  while (std::getline(is, line)) {
    if (first.empty() && !line.empty()) first = line;
    if (line.rfind("QH", 0) == 0) return line;
  }
  return first.empty() ? "qhull exit code " + std::to_string(exitcode) : first;
}

HullOut Qhull(const WrenchMatrix& W, const char* options, bool want_volume,
              const Wrench* ray = nullptr) {
  HullOut out;
  std::vector<coordT> coords(W.data(), W.data() + W.size());
  std::string cmd = std::string("qhull ") + options;
  std::vector<char> command(cmd.begin(), cmd.end());
  command.push_back('\0');
  char* text = nullptr;
  size_t text_size = 0;
  FILE* err = open_memstream(&text, &text_size);
  if (err == nullptr) {
    out.exitcode = -1;
    out.message = "cannot open a memory stream for qhull's messages";
    return out;
  }
  qhT qh_struct;
  qhT* qh = &qh_struct;
  qh_zero(qh, err);
  double normal[6] = {0, 0, 0, 0, 0, 0};
  out.exitcode =
      RunQhull(qh, static_cast<int>(W.cols()), coords.data(), command.data(), err, want_volume,
               &out.min_distance, normal, &out.volume, &out.facets, ray, &out.ray_exit);
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(err);
  if (out.exitcode != 0)
    out.message =
        QhullMessage(text ? std::string(text, text_size) : "", out.exitcode);
  std::free(text);
  out.normal = Eigen::Map<const Wrench>(normal);
  return out;
}

// ----------------------------------------------------------------------------------------------
// Force closure without a hull: Wolfe's minimum-norm-point algorithm on the
// wrench points. If the nearest point x of the hull is not the origin, u = x /
// |x| has u . w > 0 for every wrench: a certificate of no closure. Otherwise
// its final "corral" (affinely independent points whose hull holds the origin)
// seeds the expanding polytope.

struct MinNorm {
  enum Kind { kOutside, kInside, kUnsure } kind = kUnsure;
  std::vector<int> corral;
  double separation = 0;  // for kOutside: min_j u . w_j > 0
  Wrench u = Wrench::Zero();
};

// Barycentric weights (summing to 1) of the point of least norm on the affine
// hull of S.
Eigen::VectorXd AffineMinimizer(const WrenchMatrix& W,
                                const std::vector<int>& S) {
  const int k = static_cast<int>(S.size());
  Eigen::VectorXd alpha(k);
  if (k == 1) {
    alpha[0] = 1;
    return alpha;
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 8> B(6, k - 1);
  for (int i = 1; i < k; ++i) B.col(i - 1) = W.col(S[i]) - W.col(S[0]);
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1> beta =
      B.colPivHouseholderQr().solve(-W.col(S[0]));
  alpha[0] = 1 - beta.sum();
  alpha.tail(k - 1) = beta;
  return alpha;
}

MinNorm MinNormPoint(const WrenchMatrix& W, double scale) {
  MinNorm out;
  const int n = static_cast<int>(W.cols());
  const double tol = kBoundaryTol * scale;
  int j0 = 0;
  W.colwise().squaredNorm().minCoeff(&j0);
  std::vector<int> S{j0};
  Eigen::VectorXd lambda = Eigen::VectorXd::Ones(1);
  Wrench x = W.col(j0);
  for (int iter = 0; iter < 100 + 10 * n; ++iter) {
    const double nx = x.norm();
    out.corral = S;
    if (nx <= tol) {
      out.kind = MinNorm::kInside;
      return out;
    }
    int j = 0;
    const double m = (x.transpose() * W).minCoeff(&j);
    if (m > tol * nx) {
      out.kind = MinNorm::kOutside;
      out.u = x / nx;
      out.separation = m / nx;
      return out;
    }
    // Converged to a point within tolerance of the origin, or stalled: the
    // polytope decides.
    if (nx * nx - m <= 1e-15 * scale * scale ||
        std::find(S.begin(), S.end(), j) != S.end() || S.size() >= 7) {
      return out;
    }
    S.push_back(j);
    lambda.conservativeResize(S.size());
    lambda[lambda.size() - 1] = 0;
    for (;;) {
      const Eigen::VectorXd alpha = AffineMinimizer(W, S);
      if ((alpha.array() > kWeightTol).all()) {
        lambda = alpha;
        break;
      }
      double theta = 1;
      int drop = -1;
      for (int i = 0; i < alpha.size(); ++i) {
        if (alpha[i] <= kWeightTol) {
          const double t = lambda[i] / (lambda[i] - alpha[i]);
          if (drop < 0 || t < theta) {
            theta = t;
            drop = i;
          }
        }
      }
      lambda = (1 - theta) * lambda + theta * alpha;
      std::vector<int> keep_S;
      std::vector<double> keep_l;
      for (int i = 0; i < lambda.size(); ++i) {
        if (i != drop && lambda[i] > kWeightTol) {
          keep_S.push_back(S[i]);
          keep_l.push_back(lambda[i]);
        }
      }
      if (keep_S.empty())
        return out;  // numerical trouble: let the polytope decide
      S = keep_S;
      lambda = Eigen::Map<Eigen::VectorXd>(keep_l.data(), keep_l.size());
      lambda /= lambda.sum();
    }
    x.setZero();
    for (size_t i = 0; i < S.size(); ++i) x += lambda[i] * W.col(S[i]);
  }
  return out;
}

// Extends `points` (affinely independent) to 7 affinely independent points,
// each time taking the wrench farthest from their affine hull. Returns the
// affine dimension reached: 6 on success.
int ExtendToSimplex(const WrenchMatrix& W, double scale,
                    std::vector<int>* points) {
  std::vector<Wrench> basis;  // orthonormal basis of span(w_i - w_0)
  const Wrench w0 = W.col((*points)[0]);
  auto add_direction = [&](Wrench d) {
    for (int pass = 0; pass < 2; ++pass) {
      for (const Wrench& b : basis) d -= b.dot(d) * b;
    }
    const double len = d.norm();
    if (len > 0) basis.push_back(d / len);
    return len;
  };
  for (size_t i = 1; i < points->size(); ++i) {
    if (!(add_direction(W.col((*points)[i]) - w0) > kRankTol * scale))
      points->resize(i);
  }
  while (points->size() < 7) {
    int best = -1;
    double best_len = 0;
    for (int j = 0; j < W.cols(); ++j) {
      Wrench d = W.col(j) - w0;
      for (const Wrench& b : basis) d -= b.dot(d) * b;
      const double len = d.norm();
      if (len > best_len) {
        best_len = len;
        best = j;
      }
    }
    if (best < 0 || !(best_len > kRankTol * scale)) break;
    add_direction(W.col(best) - w0);
    points->push_back(best);
  }
  return static_cast<int>(points->size()) - 1;
}

// Step k of AbsDeterminant()'s LU on a[column][row] (k a constant, so that
// the loops unroll).
template <int k>
void LuStep(double (&a)[6][6]) {
  int pivot = k;
  double biggest = std::abs(a[k][k]);
  for (int i = k + 1; i < 6; ++i) {
    const double x = std::abs(a[k][i]);
    if (x > biggest) {
      biggest = x;
      pivot = i;
    }
  }
  if (biggest != 0) {
    if (pivot != k) {
      for (int c = 0; c < 6; ++c) std::swap(a[c][k], a[c][pivot]);
    }
    for (int i = k + 1; i < 6; ++i) a[k][i] /= a[k][k];
  }
  for (int j = k + 1; j < 6; ++j) {
    for (int i = k + 1; i < 6; ++i) a[j][i] -= a[k][i] * a[j][k];
  }
}

// AbsDeterminant() of a[column][row], overwriting it.
double AbsDeterminantInPlace(double (&a)[6][6]) {
  LuStep<0>(a);
  LuStep<1>(a);
  LuStep<2>(a);
  LuStep<3>(a);
  LuStep<4>(a);
  return std::abs((a[0][0] * (a[1][1] * a[2][2])) *
                  (a[3][3] * (a[4][4] * a[5][5])));
}

// ----------------------------------------------------------------------------------------------
// The expanding polytope. Q = conv(some wrenches) grows inside the GWS P. Its
// nearest facet F (normal u, offset d) is queried for the support point of P
// along u: if h(u) <= d (within kConvergeTol), F's hyperplane supports P, so
// eps(P) <= h(u) while eps(P) >= eps(Q) = d: done. Else the support point is a
// new vertex (beneath-beyond step). Q is simplicial; a new facet's normal is
// the positive combination of the two facets at its horizon ridge that is
// orthogonal to the new point (exact algebra, no re-solve); the final facet is
// re-solved from its vertices.

class ExpandingPolytope {
 public:
  // kHolds: Q's nearest facet is farther than `holds_above` from the origin
  // (HasForceClosure()'s early stop), so eps(P) >= eps(Q) > holds_above.
  enum class Status { kConverged, kNoClosure, kFailed, kHolds };

  // Storage is kept between runs (one polytope per thread), so that a warm run
  // allocates nothing. With `holds_above` (an offset) finite, the run stops
  // with kHolds as soon as the nearest facet of Q is farther than that.
  Status Run(const WrenchMatrix& W, double scale,
             const std::vector<int>& simplex, double* epsilon, Wrench* normal,
             double holds_above = std::numeric_limits<double>::infinity()) {
    W_ = &W;
    scale_ = scale;
    facets_.clear();
    heap_.clear();
    failure_.clear();
    const int n = static_cast<int>(W.cols());
    if (n > 0xffff) return Fail("more than 65535 wrenches");
    in_q_.assign(n, 0);
    inner_.setZero();
    for (int s : simplex) inner_ += W.col(s) / 7.0;
    for (int s : simplex) in_q_[s] = 1;
    vertices_ = 7;
    // Facet o leaves out simplex[o]; its vertex simplex[s] faces facet s.
    for (int o = 0; o < 7; ++o) {
      Facet f;
      int c = 0;
      for (int s = 0; s < 7; ++s) {
        if (s == o) continue;
        f.v[c] = simplex[s];
        f.nbr[c] = s;
        ++c;
      }
      if (!SolvePlane(f.v, &f.n, &f.d)) return Fail("initial simplex is flat");
      facets_.push_back(f);
      heap_.emplace_back(f.d, o);
    }
    std::make_heap(heap_.begin(), heap_.end(), std::greater<>());
    for (int iter = 0; iter <= n; ++iter) {
      int id = -1;
      while (!heap_.empty()) {
        std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
        const int top = heap_.back().second;
        heap_.pop_back();
        if (facets_[top].alive) {
          id = top;
          break;
        }
      }
      if (id < 0) return Fail("no facet left");
      const Facet& f = facets_[id];
      if (f.d > holds_above) return Status::kHolds;
      int j = 0;
      support_.noalias() = f.n.transpose() * W;
      const double h = support_.maxCoeff(&j);
      if (h <= kBoundaryTol * scale_) return Status::kNoClosure;
      if (h - f.d <= kConvergeTol * scale_) return Finish(id, epsilon, normal);
      if (in_q_[j]) return Fail("support point is already a vertex");
      const int first = facets_made();
      if (!AddPoint(j, id)) return Status::kFailed;
      for (int ti = first; ti < facets_made(); ++ti) {
        heap_.emplace_back(facets_[ti].d, ti);
        std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
      }
    }
    return Fail("more steps than points");
  }

  // After a converged Run(): adds every wrench still outside Q, so that Q is
  // the whole hull, and returns its volume as the sum of the simplices that
  // join inner_ to each facet. False (with failure()) when round-off breaks a
  // horizon; then nothing is known about the volume.
  //
  // Each wrench starts from the facet it is farthest beyond (the first such
  // facet by id on ties). The alive facets are scanned as a list of their
  // planes in id order (dead ones are tombstones until the list is compacted),
  // with the same arithmetic as a scan of the facets themselves.
  bool CompleteHull(double* volume) {
    const WrenchMatrix& W = *W_;
    planes_.clear();
    slot_.assign(facets_.size(), -1);
    for (int fi = 0; fi < facets_made(); ++fi) {
      if (facets_[fi].alive) AppendPlane(fi);
    }
    int dead = 0;
    for (int p = 0; p < W.cols(); ++p) {
      if (in_q_[p]) continue;
      const auto w = W.col(p);
      int start = -1;
      double best = kVisibleTol * scale_;
      for (const Plane& q : planes_) {
        const double dist = q.n.dot(w) - q.d;
        if (dist > best) {
          best = dist;
          start = q.id;
        }
      }
      if (start < 0) continue;
      const int first = facets_made();
      if (!AddPoint(p, start)) return false;
      for (int fi : visible_) {
        // A tombstone: its distance is -inf, never the largest.
        planes_[slot_[fi]].n.setZero();
        planes_[slot_[fi]].d = std::numeric_limits<double>::infinity();
        ++dead;
      }
      if (4 * dead > static_cast<int>(planes_.size())) {
        CompactPlanes();
        dead = 0;
      }
      slot_.resize(facets_.size(), -1);
      for (int ti = first; ti < facets_made(); ++ti) AppendPlane(ti);
    }
    double sum = 0;
    double a[6][6];  // a[k]: W.col(f.v[k]) - inner_
    for (const Facet& f : facets_) {
      if (!f.alive) continue;
      for (int k = 0; k < 6; ++k) {
        for (int r = 0; r < 6; ++r) a[k][r] = W(r, f.v[k]) - inner_[r];
      }
      sum += AbsDeterminantInPlace(a);
    }
    *volume = sum / 720.0;  // a 6-simplex is |det| / 6!
    return true;
  }

  // After CompleteHull(): the largest s with s * dir in the hull (the origin inside it).
  double RayExit(const Wrench& dir) const {
    double exit = HUGE_VAL;
    for (const Facet& f : facets_) {
      if (f.alive) exit = RayExitOf(f.d, f.n.dot(dir), exit);
    }
    return exit;
  }

  const std::string& failure() const { return failure_; }
  int vertices() const { return vertices_; }
  int facets_made() const { return static_cast<int>(facets_.size()); }

 private:
  struct Facet {
    // Vertex ids (columns of W); nbr[k] is the facet across the ridge
    // opposite v[k].
    std::array<int, 6> v{};
    std::array<int, 6> nbr{};
    // Outward unit normal and offset: n . x = d on the facet, so d is the
    // signed distance of the origin inside it.
    Wrench n = Wrench::Zero();
    double d = 0;
    // Scratch of AddPoint(): the call that visited it, n . w_p - d.
    double pdist = 0;
    int stamp = -1;
    bool visible = false;
    bool alive = true;
  };

  const WrenchMatrix& W() const { return *W_; }

  // CompleteHull()'s list of alive planes.
  void AppendPlane(int fi) {
    slot_[fi] = static_cast<int>(planes_.size());
    planes_.push_back({facets_[fi].n, facets_[fi].d, fi});
  }
  void CompactPlanes() {
    size_t kept = 0;
    for (const Plane& q : planes_) {
      if (!facets_[q.id].alive) continue;
      slot_[q.id] = static_cast<int>(kept);
      planes_[kept++] = q;
    }
    planes_.resize(kept);
  }

  Status Fail(const std::string& why) {
    failure_ = why;
    return Status::kFailed;
  }
  bool Bad(const std::string& why) {
    failure_ = why;
    return false;
  }

  // The hyperplane through 6 wrenches, oriented away from inner_.
  bool SolvePlane(const std::array<int, 6>& v, Wrench* n, double* d) const {
    Eigen::Matrix<double, 6, 5> A;
    for (int k = 1; k < 6; ++k) A.col(k - 1) = W().col(v[k]) - W().col(v[0]);
    const Eigen::HouseholderQR<Eigen::Matrix<double, 6, 5>> qr(A);
    const double rmin = qr.matrixQR().diagonal().cwiseAbs().minCoeff();
    if (!(rmin > kRankTol * scale_)) return false;
    Wrench u = qr.householderQ() * Wrench::Unit(5);
    double off = 0;
    for (int k = 0; k < 6; ++k) off += u.dot(W().col(v[k])) / 6.0;
    if (u.dot(inner_) > off) {
      u = -u;
      off = -off;
    }
    if (!(off - u.dot(inner_) > kRankTol * scale_)) return false;
    *n = u;
    *d = off;
    return true;
  }

  // The nearest facet passed the support test: re-solve its plane from its
  // vertices (its normal came from the update formula) and test again.
  Status Finish(int id, double* epsilon, Wrench* normal) {
    Wrench u;
    double d = 0;
    if (!SolvePlane(facets_[id].v, &u, &d)) {
      return Fail("nearest facet is degenerate");
    }
    support_.noalias() = u.transpose() * W();
    const double h = support_.maxCoeff();
    if (h - d > 10 * kConvergeTol * scale_) {
      return Fail("nearest facet does not support the hull");
    }
    if (h <= kBoundaryTol * scale_) return Status::kNoClosure;
    *epsilon = d;
    *normal = u;
    return Status::kConverged;
  }

  // Beneath-beyond: removes the facets that wrench p sees and cones p to the
  // horizon. False (with failure_) when the round-off makes the horizon
  // inconsistent.
  bool AddPoint(int p, int start) {
    const auto w = W().col(p);
    ++stamp_;
    visible_.clear();
    horizon_.clear();
    Facet& s = facets_[start];
    s.stamp = stamp_;
    s.visible = true;
    s.pdist = s.n.dot(w) - s.d;
    visible_.push_back(start);
    for (size_t q = 0; q < visible_.size(); ++q) {
      const int fi = visible_[q];
      for (int k = 0; k < 6; ++k) {
        const int gi = facets_[fi].nbr[k];
        Facet& g = facets_[gi];
        if (g.stamp != stamp_) {
          g.stamp = stamp_;
          g.pdist = g.n.dot(w) - g.d;
          g.visible = g.pdist > kVisibleTol * scale_;
          if (g.visible) visible_.push_back(gi);
        }
        if (!g.visible) horizon_.emplace_back(fi, k);
      }
    }
    // One new facet per horizon ridge: the ridge plus p. New facets meet
    // pairwise at the ridges joining p to the horizon's own: their keys are
    // matched in an open-addressing table as the facets are made (a cell is
    // empty unless it carries this call's stamp). A key seen a third time is
    // reported after the facets are all made, as a failure to make one is
    // reported first.
    const size_t keys = 5 * horizon_.size();
    size_t size = 16;
    while (size < 2 * keys) size *= 2;
    if (table_.size() < size) table_.resize(size);
    if (++table_stamp_ == 0) {
      std::fill(table_.begin(), table_.end(), Cell{});
      table_stamp_ = 1;
    }
    size_t matched = 0;
    bool manifold = true;
    for (const auto& [fi, k] : horizon_) {
      Facet t;
      const int gi = facets_[fi].nbr[k];
      {
        const Facet& f = facets_[fi];
        const Facet& g = facets_[gi];
        int c = 0;
        for (int i = 0; i < 6; ++i) {
          if (i != k) t.v[c++] = f.v[i];
        }
        t.v[5] = p;
        t.nbr[5] = gi;
        // The plane through the ridge and p combines f's and g's planes (both
        // hold the ridge): with a = dist(p, f) > 0 and b = dist(p, g) <= 0,
        // u = a n_g - b n_f is orthogonal to p's offset from the ridge and
        // points outward.
        const double a = f.pdist, b = g.pdist;
        const Wrench u = a * g.n - b * f.n;
        const double len = u.norm();
        if (!(len > 0)) return Bad("horizon ridge with coincident planes");
        t.n = u / len;
        t.d = (a * g.d - b * f.d) / len;
        if (!(t.d - t.n.dot(inner_) > 0)) {
          return Bad("new facet faces the interior");
        }
      }
      const int ti = static_cast<int>(facets_.size());
      // The ridge of t opposite t.v[i] (i < 5) is p and the other four of
      // t.v[0..4]; its key is those four in increasing order. Sort the five
      // once, each as id * 8 + i, and leave one out.
      std::array<uint64_t, 5> x;
      for (int i = 0; i < 5; ++i) x[i] = static_cast<uint64_t>(t.v[i]) << 3 | i;
      const auto order = [&x](int i, int j) {
        const uint64_t lo = std::min(x[i], x[j]);
        x[j] = std::max(x[i], x[j]);
        x[i] = lo;
      };
      order(0, 1), order(3, 4), order(2, 4), order(2, 3), order(1, 4);
      order(0, 3), order(0, 2), order(1, 3), order(1, 2);
      const uint64_t s0 = x[0] >> 3, s1 = x[1] >> 3, s2 = x[2] >> 3;
      const uint64_t s3 = x[3] >> 3, s4 = x[4] >> 3;
      const uint64_t low = s2 << 32 | s3 << 16 | s4;
      // without[r]: the sorted ids but the r-th.
      const std::array<uint64_t, 5> without{
          s1 << 48 | low, s0 << 48 | low, s0 << 48 | s1 << 32 | s3 << 16 | s4,
          s0 << 48 | s1 << 32 | s2 << 16 | s4,
          s0 << 48 | s1 << 32 | s2 << 16 | s3};
      std::array<uint64_t, 5> key;
      for (int r = 0; r < 5; ++r) key[x[r] & 7] = without[r];
      facets_.push_back(t);
      // Point g's side of the ridge at the new facet.
      bool relinked = false;
      for (int& r : facets_[gi].nbr) {
        if (r == fi) {
          r = ti;
          relinked = true;
          break;
        }
      }
      if (!relinked) return Bad("horizon neighbour does not point back");
      Facet* const facets = facets_.data();
      Cell* const table = table_.data();
      for (int i = 0; i < 5; ++i) {
        size_t h = static_cast<size_t>((key[i] * 0x9E3779B97F4A7C15ull) >> 40) &
                   (size - 1);
        while (table[h].stamp == table_stamp_ && table[h].key != key[i]) {
          h = (h + 1) & (size - 1);
        }
        Cell& cell = table[h];
        if (cell.stamp != table_stamp_) {
          cell = {key[i], ti * 8 + i, table_stamp_};
          continue;
        }
        if (cell.slot < 0) {
          manifold = false;
          continue;
        }
        facets[cell.slot >> 3].nbr[cell.slot & 7] = ti;
        facets[ti].nbr[i] = cell.slot >> 3;
        cell.slot = -1;
        ++matched;
      }
    }
    if (!manifold) return Bad("horizon is not a closed manifold");
    if (2 * matched != keys) return Bad("open horizon");
    for (int fi : visible_) facets_[fi].alive = false;
    in_q_[p] = 1;
    ++vertices_;
    return true;
  }

  const WrenchMatrix* W_ = nullptr;
  double scale_ = 1;
  // Strictly inside Q: the initial simplex's centroid.
  Wrench inner_ = Wrench::Zero();
  std::vector<Facet> facets_;
  // (offset, facet): a min-heap; dead facets are skipped when popped.
  std::vector<std::pair<double, int>> heap_;
  std::vector<char> in_q_;
  Eigen::Matrix<double, 1, Eigen::Dynamic> support_;
  std::vector<int> visible_;
  // (visible facet, slot of the horizon ridge in it).
  std::vector<std::pair<int, int>> horizon_;
  // Hash table of ridge keys (4 sorted vertex ids, 16 bits each) to
  // facet * 8 + slot (-1: matched twice).
  struct Cell {
    uint64_t key = 0;
    int slot = -1;
    uint32_t stamp = 0;
  };
  std::vector<Cell> table_;
  uint32_t table_stamp_ = 0;
  // CompleteHull(): the alive facets' planes in id order and each facet's
  // place among them.
  struct Plane {
    Wrench n;
    double d;
    int id;
  };
  std::vector<Plane> planes_;
  std::vector<int> slot_;
  int stamp_ = 0;
  int vertices_ = 0;
  std::string failure_;
};

QualityResult NoClosure(QualityResult r, const std::string& reason) {
  r.force_closure = false;
  r.epsilon = 0;
  r.volume = 0;
  r.lift = 0;
  r.weakest.setZero();
  r.reason = reason;
  return r;
}

// The wrench [u; 0] of QualityOptions::lift_direction u (unit), if asked for.
std::optional<Wrench> LiftWrench(const QualityOptions& options) {
  if (!options.lift_direction) return std::nullopt;
  Wrench d = Wrench::Zero();
  d.head<3>() = options.lift_direction->normalized();
  return d;
}

void CheckOptions(const QualityOptions& options) {
  std::string error;
  if (!options.IsValid(&error))
    throw std::invalid_argument("QualityOptions: " + error);
}

// The volume of the hull of W, cheapest first: qhull without merging ('Q0'),
// which reports a precision error rather than a wrong hull when the input is
// too degenerate for it; then qhull's default merging.
HullOut VolumeHull(const WrenchMatrix& W, const Wrench* ray = nullptr) {
  HullOut out = Qhull(W, "Q0", true, ray);
  if (out.exitcode != 0) out = Qhull(W, "", true, ray);
  return out;
}

// EvaluateQuality()'s steps before the expanding polytope: the input check,
// the frame, the merged wrenches and the minimum-norm-point test, which may
// decide "no closure" (ready = false) or give the initial 6-simplex. With
// `explain`, `reason` (for no closure) and `method` say why and how; without,
// they stay empty (HasForceClosure() makes no text).
struct Prepared {
  bool ready = false;
  WrenchMatrix W;
  double scale = 0;
  std::vector<int> simplex;
  // The contacts left by the reduction (indices, ascending), and those
  // contacts when some were left out (else empty: the input serves).
  std::vector<int> kept;
  std::vector<Contact> corners;
  std::string reason;
  std::string method;
};

void Prepare(const std::vector<Contact>& contacts,
             const QualityOptions& options, bool explain, Prepared* out) {
  if (explain) out->method = "fast: input check";
  out->reason = CheckContacts(contacts);
  if (!out->reason.empty()) return;
  const Frame frame = ResolveFrame(contacts, options);
  if (!frame.reason.empty()) {
    out->reason = frame.reason;
    return;
  }
  int distinct = 0;
  if (options.reduce_contacts) {
    out->kept = ReduceContacts(contacts, frame.rho);
  } else {
    out->kept.resize(contacts.size());
    for (size_t i = 0; i < contacts.size(); ++i) out->kept[i] = static_cast<int>(i);
  }
  if (out->kept.size() < contacts.size()) {
    out->corners.clear();
    for (int i : out->kept) out->corners.push_back(contacts[i]);
    out->W = BuildWrenches(out->corners, options.edges, frame, true, &distinct);
  } else {
    out->W = BuildWrenches(contacts, options.edges, frame, true, &distinct);
  }
  if (distinct < 2) {
    if (explain) out->reason = "all contacts coincide";
    return;
  }
  const WrenchMatrix& W = out->W;
  out->scale = W.colwise().norm().maxCoeff();
  const MinNorm mn = MinNormPoint(W, out->scale);
  if (mn.kind == MinNorm::kOutside) {
    if (explain) {
      out->method = "fast: minimum-norm-point test, no hull";
      out->reason =
          "the origin is outside the wrench hull: every wrench has a "
          "component >= " +
          Num(mn.separation) + " along " + Vec(mn.u);
    }
    return;
  }
  out->simplex = mn.corral;
  const int dim = ExtendToSimplex(W, out->scale, &out->simplex);
  if (dim < 6) {
    if (explain) {
      out->method = "fast: minimum-norm-point test, no hull";
      out->reason = "the wrenches span only a " + std::to_string(dim) +
                    "-dimensional subspace";
    }
    return;
  }
  out->ready = true;
}

// `options` with the torque reference point and scale resolved from all of
// `contacts`, so that the reference of a reduced set measures the same hull.
QualityOptions ReferenceOptions(const std::vector<Contact>& contacts,
                                const QualityOptions& options) {
  QualityOptions o = options;
  const Frame frame = ResolveFrame(contacts, options);
  o.center = frame.center;
  o.torque_scale = frame.rho;
  return o;
}

// One polytope per thread: its storage is kept between runs.
ExpandingPolytope& ThreadPolytope() {
  thread_local ExpandingPolytope polytope;
  return polytope;
}

}  // namespace

double AbsDeterminant(const Eigen::Matrix<double, 6, 6>& A) {
  double a[6][6];
  for (int c = 0; c < 6; ++c) {
    for (int r = 0; r < 6; ++r) a[c][r] = A(r, c);
  }
  return AbsDeterminantInPlace(a);
}

}  // namespace internal

using internal::Num;
using internal::Vec;

std::string Contact::ToString() const {
  return "Contact(p=" + Vec(p_W) + ", n=" + Vec(nhat_W) +
         ", mu=" + Num(friction) + ")";
}

bool QualityOptions::IsValid(std::string* error) const {
  std::string why;
  if (edges < 3 || edges > 1024) {
    why = "edges must be in [3, 1024]; got " + std::to_string(edges);
  } else if (center && !center->allFinite()) {
    why = "center must be finite; got " + Vec(*center);
  } else if (torque_scale &&
             !(std::isfinite(*torque_scale) && *torque_scale > 0)) {
    why = "torque_scale must be finite and > 0; got " + Num(*torque_scale);
  } else if (lift_direction && !(lift_direction->allFinite() && lift_direction->norm() > 0)) {
    why = "lift_direction must be finite and non-zero; got " + Vec(*lift_direction);
  }
  if (error) *error = why;
  return why.empty();
}

std::string QualityResult::ToString() const {
  std::ostringstream os;
  os << "force closure: " << (force_closure ? "yes" : "no") << "\n"
     << "epsilon: " << Num(epsilon) << "\n"
     << "volume: " << Num(volume) << "\n"
     << "weakest wrench direction: " << Vec(weakest) << "\n";
  if (!reason.empty()) os << "reason: " << reason << "\n";
  if (!method.empty()) os << "method: " << method << "\n";
  return os.str();
}

void FrictionTangents(const Eigen::Vector3d& nhat, Eigen::Vector3d* t1,
                      Eigen::Vector3d* t2) {
  int axis = 0;
  for (int a = 1; a < 3; ++a) {
    if (std::abs(nhat[a]) < std::abs(nhat[axis])) axis = a;
  }
  *t1 = nhat.cross(Eigen::Vector3d::Unit(axis)).normalized();
  *t2 = nhat.cross(*t1);
}

std::vector<Wrench> GraspWrenches(const std::vector<Contact>& contacts,
                                  int edges, const Eigen::Vector3d& center,
                                  double torque_scale) {
  if (edges < 1)
    throw std::invalid_argument("GraspWrenches: edges must be >= 1; got " +
                                std::to_string(edges));
  if (!center.allFinite())
    throw std::invalid_argument("GraspWrenches: center must be finite; got " +
                                Vec(center));
  if (!(std::isfinite(torque_scale) && torque_scale > 0)) {
    throw std::invalid_argument(
        "GraspWrenches: torque_scale must be finite and > 0; got " +
        Num(torque_scale));
  }
  for (size_t i = 0; i < contacts.size(); ++i) {
    std::vector<Contact> one{contacts[i],
                             contacts[i]};  // CheckContacts wants two
    const std::string why = internal::CheckContacts(one);
    if (!why.empty()) {
      throw std::invalid_argument("GraspWrenches: contact " +
                                  std::to_string(i) +
                                  why.substr(why.find(':')));
    }
  }
  internal::Frame frame;
  frame.center = center;
  frame.rho = torque_scale;
  const internal::WrenchMatrix W =
      internal::BuildWrenches(contacts, edges, frame, false, nullptr);
  std::vector<Wrench> out(W.cols());
  for (Eigen::Index j = 0; j < W.cols(); ++j) out[j] = W.col(j);
  return out;
}

std::vector<int> ReduceContacts(const std::vector<Contact>& contacts,
                                double torque_scale) {
  // A patch: its first contact's link, friction, normal, tangents and plane
  // offset n . p, and its members.
  struct Patch {
    int link;
    double mu;
    Eigen::Vector3d n, t1, t2;
    double offset;
    std::vector<int> members;
  };
  const double tol = internal::kMergeTol;
  std::vector<Patch> patches;
  for (size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    const Eigen::Vector3d n = c.nhat_W.normalized();
    Eigen::Vector3d t1, t2;
    FrictionTangents(n, &t1, &t2);
    Patch* home = nullptr;
    for (Patch& g : patches) {
      if (g.link == c.link && g.mu == c.friction && (g.n - n).norm() <= tol &&
          (g.t1 - t1).norm() <= tol &&
          std::abs(g.n.dot(c.p_W) - g.offset) <= tol * torque_scale) {
        home = &g;
        break;
      }
    }
    if (!home) {
      patches.push_back({c.link, c.friction, n, t1, t2, n.dot(c.p_W), {}});
      home = &patches.back();
    }
    home->members.push_back(static_cast<int>(i));
  }
  std::vector<char> keep(contacts.size(), 0);
  std::vector<Eigen::Vector2d> q;
  for (const Patch& g : patches) {
    if (g.members.size() < 3) {
      for (int i : g.members) keep[i] = 1;
      continue;
    }
    q.clear();
    for (int i : g.members) {
      const Eigen::Vector3d& p = contacts[i].p_W;
      q.emplace_back(g.t1.dot(p), g.t2.dot(p));
    }
    for (int k : internal::HullCorners2d(q)) keep[g.members[k]] = 1;
  }
  std::vector<int> kept;
  for (size_t i = 0; i < contacts.size(); ++i) {
    if (keep[i]) kept.push_back(static_cast<int>(i));
  }
  return kept;
}

QualityResult EvaluateQualityReference(const std::vector<Contact>& contacts,
                                       const QualityOptions& options) {
  internal::CheckOptions(options);
  QualityResult r;
  r.method = "reference: input check";
  const std::string why = internal::CheckContacts(contacts);
  if (!why.empty()) return internal::NoClosure(r, why);
  const internal::Frame frame = internal::ResolveFrame(contacts, options);
  if (!frame.reason.empty()) return internal::NoClosure(r, frame.reason);
  const internal::WrenchMatrix W =
      internal::BuildWrenches(contacts, options.edges, frame, false, nullptr);
  for (size_t i = 0; i < contacts.size(); ++i)
    r.wrench_contacts.push_back(static_cast<int>(i));
  const double scale = W.colwise().norm().maxCoeff();
  const std::optional<Wrench> lift = internal::LiftWrench(options);
  const internal::HullOut hull =
      internal::Qhull(W, "", options.compute_volume, lift ? &*lift : nullptr);
  r.method = "reference: qhull of " + std::to_string(W.cols()) + " wrenches";
  if (hull.exitcode != 0)
    return internal::NoClosure(r, "qhull failed: " + hull.message);
  r.method += ", " + std::to_string(hull.facets) + " facets";
  if (!(hull.min_distance > internal::kBoundaryTol * scale)) {
    return internal::NoClosure(r,
                               "the origin is not strictly inside the wrench "
                               "hull (nearest facet at signed distance " +
                                   Num(hull.min_distance) + ")");
  }
  r.force_closure = true;
  r.epsilon = hull.min_distance;
  r.weakest = hull.normal;
  r.volume = hull.volume;
  if (lift) r.lift = hull.ray_exit;
  return r;
}

QualityResult EvaluateQuality(const std::vector<Contact>& contacts,
                              const QualityOptions& options) {
  internal::CheckOptions(options);
  QualityResult r;
  internal::Prepared s;
  internal::Prepare(contacts, options, true, &s);
  r.method = s.method;
  r.wrench_contacts = s.kept;
  if (!s.ready) return internal::NoClosure(r, s.reason);
  const internal::WrenchMatrix& W = s.W;
  const double scale = s.scale;
  internal::ExpandingPolytope& polytope = internal::ThreadPolytope();
  double epsilon = 0;
  Wrench normal = Wrench::Zero();
  const auto status = polytope.Run(W, scale, s.simplex, &epsilon, &normal);
  if (status == internal::ExpandingPolytope::Status::kFailed) {
    // The reference of the contacts left by the reduction: the same hull.
    QualityResult ref =
        EvaluateQualityReference(s.corners.empty() ? contacts : s.corners,
                                 internal::ReferenceOptions(contacts, options));
    ref.wrench_contacts = s.kept;
    ref.method = "fast: fell back to the reference (" + polytope.failure() +
                 "); " + ref.method;
    return ref;
  }
  r.method = "fast: expanding polytope, " +
             std::to_string(polytope.vertices()) + " of " +
             std::to_string(W.cols()) + " wrenches (" +
             std::to_string(s.kept.size()) + " of " +
             std::to_string(contacts.size()) + " contacts), " +
             std::to_string(polytope.facets_made()) + " facets";
  if (status == internal::ExpandingPolytope::Status::kNoClosure ||
      !(epsilon > internal::kBoundaryTol * scale)) {
    return internal::NoClosure(
        r,
        "the origin is not strictly inside the wrench hull (on its boundary)");
  }
  r.force_closure = true;
  r.epsilon = epsilon;
  r.weakest = normal;
  const std::optional<Wrench> lift = internal::LiftWrench(options);
  if (options.compute_volume || lift) {
    // The volume and the lift both need the whole hull.
    const char* what = options.compute_volume ? "volume" : "lift";
    double volume = 0;
    if (polytope.CompleteHull(&volume)) {
      if (options.compute_volume) r.volume = volume;
      if (lift) r.lift = polytope.RayExit(*lift);
      r.method += std::string("; ") + what + " from the completed hull, " +
                  std::to_string(polytope.vertices()) + " vertices";
    } else {
      const internal::HullOut hull = internal::VolumeHull(W, lift ? &*lift : nullptr);
      if (hull.exitcode != 0) {
        r.method += std::string("; ") + what + " failed: " + hull.message;
      } else {
        if (options.compute_volume) r.volume = hull.volume;
        if (lift) r.lift = hull.ray_exit;
        r.method += std::string("; ") + what + " by qhull (" + polytope.failure() + "), " +
                    std::to_string(hull.facets) + " facets";
      }
    }
  }
  return r;
}

bool HasForceClosure(const std::vector<Contact>& contacts,
                     const QualityOptions& options) {
  internal::CheckOptions(options);
  internal::Prepared s;
  internal::Prepare(contacts, options, false, &s);
  if (!s.ready) return false;
  double epsilon = 0;
  Wrench normal = Wrench::Zero();
  const auto status =
      internal::ThreadPolytope().Run(s.W, s.scale, s.simplex, &epsilon, &normal,
                                     internal::kHoldsMargin * s.scale);
  switch (status) {
    case internal::ExpandingPolytope::Status::kHolds:
      return true;
    case internal::ExpandingPolytope::Status::kConverged:
      return epsilon > internal::kBoundaryTol * s.scale;
    case internal::ExpandingPolytope::Status::kNoClosure:
      return false;
    case internal::ExpandingPolytope::Status::kFailed:
      break;
  }
  // As EvaluateQuality() does when the polytope fails.
  return EvaluateQualityReference(s.corners.empty() ? contacts : s.corners,
                                  internal::ReferenceOptions(contacts, options))
      .force_closure;
}

}  // namespace planning
