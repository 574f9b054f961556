#include "model/object_meshes.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace model {
namespace internal {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Ring = std::vector<Vector3d>;
// Vertex indices of a ring grid: grid[row][column]; columns wrap around.
using Grid = std::vector<std::vector<int>>;

// ---------------------------------------------------------------------------------------------
// Building blocks. A surface is a stack of rings of equal size. Rings advance
// along a direction d and each ring runs counter-clockwise about d (right-hand
// rule): then the quads between them face outward. Parts are joined by cutting
// a rectangular hole of grid cells in one and stitching its rim to the open end
// ring of the other with a band of triangles.

Grid AddRings(TriangleMesh* m, const std::vector<Ring>& rings) {
  Grid g;
  for (const Ring& ring : rings) {
    if (ring.size() != rings.front().size())
      throw std::logic_error("AddRings: ring sizes differ");
    std::vector<int> row;
    for (const Vector3d& p : ring) {
      row.push_back(static_cast<int>(m->vertices.size()));
      m->vertices.push_back(p);
    }
    g.push_back(row);
  }
  return g;
}

// Quads between consecutive rows of g, except the cells (row, column) for which
// skip() is true.
void AddBands(TriangleMesh* m, const Grid& g,
              const std::function<bool(int, int)>& skip = {}) {
  for (size_t i = 0; i + 1 < g.size(); ++i) {
    const int n = static_cast<int>(g[i].size());
    for (int j = 0; j < n; ++j) {
      if (skip && skip(static_cast<int>(i), j)) continue;
      const int j1 = (j + 1) % n;
      m->triangles.emplace_back(g[i][j], g[i][j1], g[i + 1][j1]);
      m->triangles.emplace_back(g[i][j], g[i + 1][j1], g[i + 1][j]);
    }
  }
}

int AddVertex(TriangleMesh* m, const Vector3d& p) {
  m->vertices.push_back(p);
  return static_cast<int>(m->vertices.size()) - 1;
}

// Closes the first ring of a stack with a fan to the point p (before the ring
// along d).
void AddStartPole(TriangleMesh* m, const std::vector<int>& ring,
                  const Vector3d& p) {
  const int c = AddVertex(m, p);
  const int n = static_cast<int>(ring.size());
  for (int j = 0; j < n; ++j)
    m->triangles.emplace_back(c, ring[(j + 1) % n], ring[j]);
}

// Closes the last ring of a stack with a fan to the point p (beyond the ring
// along d).
void AddEndPole(TriangleMesh* m, const std::vector<int>& ring,
                const Vector3d& p) {
  const int c = AddVertex(m, p);
  const int n = static_cast<int>(ring.size());
  for (int j = 0; j < n; ++j)
    m->triangles.emplace_back(ring[j], ring[(j + 1) % n], c);
}

Vector3d Mean(const TriangleMesh& m, const std::vector<int>& ring) {
  Vector3d c = Vector3d::Zero();
  for (int v : ring) c += m.vertices[v];
  return c / static_cast<double>(ring.size());
}

// A rectangle of grid cells: rows [row0, row0 + rows), columns col0 .. col0 +
// cols - 1 (wrapping).
struct Hole {
  int row0, rows, col0, cols;
  bool Contains(int i, int j, int n) const {
    const int dj = ((j - col0) % n + n) % n;
    return i >= row0 && i < row0 + rows && dj < cols;
  }
};

// The 2 (rows + cols) vertices around a hole, in order.
std::vector<int> HoleRim(const Grid& g, const Hole& h) {
  const int n = static_cast<int>(g[0].size());
  auto at = [&](int i, int j) { return g[i][((j % n) + n) % n]; };
  std::vector<int> rim;
  for (int j = 0; j < h.cols; ++j) rim.push_back(at(h.row0, h.col0 + j));
  for (int i = 0; i < h.rows; ++i)
    rim.push_back(at(h.row0 + i, h.col0 + h.cols));
  for (int j = h.cols; j > 0; --j)
    rim.push_back(at(h.row0 + h.rows, h.col0 + j));
  for (int i = h.rows; i > 0; --i) rim.push_back(at(h.row0 + i, h.col0));
  return rim;
}

bool HasHalfEdge(const TriangleMesh& m, int u, int v) {
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] == u && t[(k + 1) % 3] == v) return true;
    }
  }
  return false;
}

// Orders a boundary loop the way the mesh's triangles run along it.
std::vector<int> Oriented(const TriangleMesh& m, std::vector<int> loop) {
  if (HasHalfEdge(m, loop[0], loop[1])) return loop;
  if (!HasHalfEdge(m, loop[1], loop[0]))
    throw std::logic_error("Oriented: not a mesh boundary");
  std::reverse(loop.begin(), loop.end());
  return loop;
}

// Joins two open boundary loops of equal length with a band of triangles whose
// orientation agrees with both, matching the vertices by the cyclic shift that
// keeps the band shortest.
void Stitch(TriangleMesh* m, const std::vector<int>& loop_a,
            const std::vector<int>& loop_b) {
  if (loop_a.size() != loop_b.size())
    throw std::logic_error("Stitch: loop sizes differ");
  const int n = static_cast<int>(loop_a.size());
  const std::vector<int> a = Oriented(*m, loop_a);
  std::vector<int> c = Oriented(*m, loop_b);
  std::reverse(c.begin(), c.end());
  int best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int s = 0; s < n; ++s) {
    double cost = 0;
    for (int i = 0; i < n; ++i) {
      cost += (m->vertices[a[i]] - m->vertices[c[(i + s) % n]]).squaredNorm();
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = s;
    }
  }
  for (int i = 0; i < n; ++i) {
    const int a0 = a[i], a1 = a[(i + 1) % n];
    const int c0 = c[(i + best) % n], c1 = c[(i + 1 + best) % n];
    m->triangles.emplace_back(a1, a0, c0);
    m->triangles.emplace_back(a1, c0, c1);
  }
}

// Drops the vertices no triangle uses (those inside the holes cut for joints),
// keeping order.
void RemoveUnusedVertices(TriangleMesh* m) {
  std::vector<int> index(m->vertices.size(), -1);
  for (const auto& t : m->triangles) {
    for (int k = 0; k < 3; ++k) index[t[k]] = 0;
  }
  std::vector<Vector3d> kept;
  for (size_t i = 0; i < index.size(); ++i) {
    if (index[i] < 0) continue;
    index[i] = static_cast<int>(kept.size());
    kept.push_back(m->vertices[i]);
  }
  for (auto& t : m->triangles)
    t = Eigen::Vector3i(index[t[0]], index[t[1]], index[t[2]]);
  m->vertices = kept;
}

// Appends `part` to `m`; returns the offset of its vertex indices.
int Merge(TriangleMesh* m, const TriangleMesh& part) {
  const int base = static_cast<int>(m->vertices.size());
  m->Append(part);
  return base;
}

std::vector<int> Shifted(std::vector<int> v, int base) {
  for (int& i : v) i += base;
  return v;
}

// Points of the arc about `center` from angle a0 to a1 (radians), excluding the
// first.
void AppendArc(std::vector<Vector2d>* out, const Vector2d& center,
               double radius, double a0, double a1, int pieces) {
  for (int k = 1; k <= pieces; ++k) {
    const double a = a0 + (a1 - a0) * k / pieces;
    out->push_back(center + radius * Vector2d(std::cos(a), std::sin(a)));
  }
}

// Points of the segment to `to`, in pieces no longer than max_step, excluding
// the start.
void AppendLine(std::vector<Vector2d>* out, const Vector2d& to,
                double max_step) {
  const Vector2d from = out->back();
  const int pieces =
      std::max(1, static_cast<int>(std::ceil((to - from).norm() / max_step)));
  for (int k = 1; k <= pieces; ++k)
    out->push_back(from + (to - from) * k / pieces);
}

// A corner of a 2-D polyline, rounded by a circular arc of radius `fillet` (0:
// sharp).
struct Corner {
  Vector2d p;
  double fillet = 0;
};

// The polyline through the corners with each inner corner rounded, sampled with
// straight pieces no longer than max_step and arc pieces of at most max_angle.
std::vector<Vector2d> Filleted(const std::vector<Corner>& corners,
                               double max_step, double max_angle) {
  std::vector<Vector2d> out = {corners.front().p};
  for (size_t i = 1; i + 1 < corners.size(); ++i) {
    const Vector2d& p = corners[i].p;
    const double rho = corners[i].fillet;
    const Vector2d u = (corners[i - 1].p - p).normalized(),
                   v = (corners[i + 1].p - p).normalized();
    const double half = 0.5 * std::acos(std::clamp(u.dot(v), -1.0, 1.0));
    if (rho <= 0 || half > M_PI / 2 - 1e-9) {
      AppendLine(&out, p, max_step);
      continue;
    }
    const double d = rho / std::tan(half);
    if (d > (corners[i - 1].p - p).norm() ||
        d > (corners[i + 1].p - p).norm()) {
      throw std::logic_error("Filleted: fillet too large for its corner");
    }
    const Vector2d center = p + (u + v).normalized() * rho / std::sin(half);
    const Vector2d t1 = p + u * d, t2 = p + v * d;
    AppendLine(&out, t1, max_step);
    const double a0 = std::atan2(t1.y() - center.y(), t1.x() - center.x());
    double da = std::atan2(t2.y() - center.y(), t2.x() - center.x()) - a0;
    while (da > M_PI) da -= 2 * M_PI;
    while (da < -M_PI) da += 2 * M_PI;
    // At most max_angle per piece, but no piece shorter than kMinArcPiece on
    // small fillets.
    constexpr double kMinArcPiece = 0.0005;
    const int by_angle = static_cast<int>(std::ceil(std::abs(da) / max_angle));
    const int by_length =
        static_cast<int>(std::ceil(rho * std::abs(da) / kMinArcPiece));
    AppendArc(&out, center, rho, a0, a0 + da,
              std::max(1, std::min(by_angle, by_length)));
  }
  AppendLine(&out, corners.back().p, max_step);
  return out;
}

// The rings of the surface of revolution about z of a (radius, z) profile with
// segments columns; column 0 is at +x. Profile points on the axis are left out
// (the caller closes them with poles).
std::vector<Ring> RevolveRings(const std::vector<Vector2d>& profile,
                               int segments) {
  std::vector<Ring> rings;
  for (const Vector2d& rz : profile) {
    if (rz.x() <= 0) continue;
    Ring ring;
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * M_PI * j / segments;
      ring.emplace_back(rz.x() * std::cos(a), rz.x() * std::sin(a), rz.y());
    }
    rings.push_back(ring);
  }
  return rings;
}

double SmoothStep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

double Lerp(double a, double b, double t) { return a + (b - a) * t; }

// sign(c) |c|^e: the superellipse's coordinate function.
double SignedPow(double c, double e) {
  return std::copysign(std::pow(std::abs(c), e), c);
}

// ---------------------------------------------------------------------------------------------
// Mug: a cup of revolution with a torus-section handle at +x.

TriangleMesh Mug() {
  constexpr double kR = 0.040;      // outer radius
  constexpr double kH = 0.100;      // height
  constexpr double kWall = 0.004;   // wall thickness
  constexpr double kFloor = 0.008;  // floor thickness
  constexpr double kFoot = 0.004;   // fillet of the outer bottom edge
  constexpr double kInner =
      0.004;                     // fillet where the inner wall meets the floor
  constexpr int kSegments = 64;  // around the cup
  // Handle: attached where the holes are centred, bulging out to kHandleX (its
  // centre line).
  constexpr double kAttachLow = 0.032, kAttachHigh = 0.080;
  constexpr double kHoleHalf =
      0.006;  // half-height of each hole in the wall (four rows of 3 mm)
  constexpr int kHoleCols = 4;  // hole width: 4 columns of 5.6 degrees
  constexpr double kHandleX = 0.072;
  constexpr double kGap =
      0.003;  // the handle's end rings stand this far off the wall
  constexpr double kHalfWidth = 0.0065,
                   kHalfThick = 0.0055;  // rounded-rectangle cross-section
  constexpr double kRoundness =
      0.7;  // superellipse exponent: 1 is an ellipse, toward 0 a box
  constexpr int kTubeSides = 2 * (kHoleCols + 4);  // = the hole rim's length
  constexpr int kTubeRings = 40;

  // Profile from the bottom centre out and up the outside, over the rim, down
  // the inside to the centre of the floor. The outer wall has rows every 4 mm
  // around each attachment height.
  std::vector<Vector2d> p = {{0, 0}, {0.5 * (kR - kFoot), 0}, {kR - kFoot, 0}};
  AppendArc(&p, {kR - kFoot, kFoot}, kFoot, -M_PI / 2, 0, 4);
  std::vector<double> wall_z = {0.012, 0.020, 0.064, 0.093, kH - kWall / 2};
  for (double zc : {kAttachLow, kAttachHigh}) {
    for (int k = -2; k <= 2; ++k) wall_z.push_back(zc + k * kHoleHalf / 2);
  }
  for (double zc : {0.048, 0.056}) wall_z.push_back(zc);
  std::sort(wall_z.begin(), wall_z.end());
  for (double z : wall_z) p.emplace_back(kR, z);
  AppendArc(&p, {kR - kWall / 2, kH - kWall / 2}, kWall / 2, 0, M_PI, 6);
  AppendLine(&p, {kR - kWall, kFloor + kInner}, 0.015);
  AppendArc(&p, {kR - kWall - kInner, kFloor + kInner}, kInner, 0, -M_PI / 2,
            4);
  p.emplace_back(0.5 * (kR - kWall - kInner), kFloor);
  p.emplace_back(0, kFloor);

  TriangleMesh m;
  const Grid g = AddRings(&m, RevolveRings(p, kSegments));
  // Row of a ring at height z on the outer wall (rings skip the bottom pole:
  // row = index - 1).
  auto wall_row = [&](double z) {
    for (size_t k = 0; k < p.size(); ++k) {
      if (std::abs(p[k].x() - kR) < 1e-12 && std::abs(p[k].y() - z) < 1e-12)
        return int(k) - 1;
    }
    throw std::logic_error("Mug: no wall row at the hole");
  };
  std::vector<Hole> holes;
  for (double zc : {kAttachLow, kAttachHigh}) {
    holes.push_back({wall_row(zc - kHoleHalf), 4, -kHoleCols / 2, kHoleCols});
  }
  AddBands(&m, g, [&](int i, int j) {
    return holes[0].Contains(i, j, kSegments) ||
           holes[1].Contains(i, j, kSegments);
  });
  AddStartPole(&m, g.front(), Vector3d::Zero());
  AddEndPole(&m, g.back(), Vector3d(0, 0, kFloor));

  // Handle centre line: the arc in the xz plane through the two attachment
  // points (kGap off the wall) and (kHandleX, 0, mid-height).
  const double zc = 0.5 * (kAttachLow + kAttachHigh),
               half_span = 0.5 * (kAttachHigh - kAttachLow);
  const double u = kR + kGap;
  const double xc = (kHandleX * kHandleX - u * u - half_span * half_span) /
                    (2 * (kHandleX - u));
  const double a = kHandleX - xc;
  const double phi_end = std::acos((u - xc) / a);
  std::vector<Ring> tube;
  for (int k = 0; k <= kTubeRings; ++k) {
    const double phi = -phi_end + 2 * phi_end * k / kTubeRings;
    const Vector3d n(std::cos(phi), 0,
                     std::sin(phi));  // n x y = the centre line's tangent
    const Vector3d c = Vector3d(xc, 0, zc) + a * n;
    Ring ring;
    for (int j = 0; j < kTubeSides; ++j) {
      const double psi = 2 * M_PI * j / kTubeSides;
      ring.push_back(c + kHalfThick * SignedPow(std::cos(psi), kRoundness) * n +
                     kHalfWidth * SignedPow(std::sin(psi), kRoundness) *
                         Vector3d::UnitY());
    }
    tube.push_back(ring);
  }
  TriangleMesh handle;
  const Grid h = AddRings(&handle, tube);
  AddBands(&handle, h);
  const int base = Merge(&m, handle);
  Stitch(&m, HoleRim(g, holes[0]), Shifted(h.front(), base));
  Stitch(&m, HoleRim(g, holes[1]), Shifted(h.back(), base));
  RemoveUnusedVertices(&m);
  return m;
}

// ---------------------------------------------------------------------------------------------
// Phone handset: a loft along x of superellipse cross-sections; thick at the
// ends (ear and mouth pieces, down to the table), thin in the middle (the
// handle), domed at both tips.

TriangleMesh Phone() {
  constexpr double kHalfLength = 0.105;
  constexpr double kDome = 0.020;  // length of the rounded tip
  constexpr int kSides =
      40;  // around each cross-section (a multiple of 4: flat bottom point)
  constexpr double kExponent = 0.5;  // superellipse |y/a|^4 + |z/b|^4 = 1
  // Cross-section of the handle (middle) and of the ear/mouth pieces (ends);
  // top at z = 0.048.
  constexpr double kHandleHalfWidth = 0.020, kHandleCentre = 0.038,
                   kHandleHalfHeight = 0.010;
  constexpr double kCupHalfWidth = 0.025, kCupCentre = 0.024,
                   kCupHalfHeight = 0.024;
  constexpr double kBlend0 = 0.040,
                   kBlend1 = 0.062;  // |x| over which handle turns into cup

  std::vector<double> xs;
  const double flat = kHalfLength - kDome;
  for (int k = 7; k >= 1; --k)
    xs.push_back(-(flat + kDome * std::sin(M_PI / 2 * k / 8)));
  for (int k = 0; k <= 42; ++k) xs.push_back(-flat + 2 * flat * k / 42);
  for (int k = 1; k <= 7; ++k)
    xs.push_back(flat + kDome * std::sin(M_PI / 2 * k / 8));

  std::vector<Ring> rings;
  for (double x : xs) {
    const double s = std::abs(x);
    const double w = SmoothStep(kBlend0, kBlend1, s);
    const double dome =
        s > flat ? std::sqrt(std::max(0.0, 1 - std::pow((s - flat) / kDome, 2)))
                 : 1.0;
    const double a = Lerp(kHandleHalfWidth, kCupHalfWidth, w) * dome;
    const double b = Lerp(kHandleHalfHeight, kCupHalfHeight, w) * dome;
    const double zc = Lerp(kHandleCentre, kCupCentre, w);
    Ring ring;
    for (int j = 0; j < kSides; ++j) {
      const double t = 2 * M_PI * j /
                       kSides;  // from +y toward +z: counter-clockwise about +x
      ring.emplace_back(x, a * SignedPow(std::cos(t), kExponent),
                        zc + b * SignedPow(std::sin(t), kExponent));
    }
    rings.push_back(ring);
  }
  TriangleMesh m;
  const Grid g = AddRings(&m, rings);
  AddBands(&m, g);
  AddStartPole(&m, g.front(), Vector3d(-kHalfLength, 0, kCupCentre));
  AddEndPole(&m, g.back(), Vector3d(kHalfLength, 0, kCupCentre));
  return m;
}

// ---------------------------------------------------------------------------------------------
// Erlenmeyer flask: a hollow surface of revolution.

TriangleMesh Flask() {
  constexpr double kBase =
      0.052;  // outer radius at the table (before the base fillet)
  constexpr double kShoulder = 0.125;  // height where the cone meets the neck
  constexpr double kNeck = 0.017;      // outer neck radius
  constexpr double kTop = 0.180;
  constexpr double kWall = 0.002, kBottom = 0.003;
  constexpr double kLipOut = 0.0022, kLipHeight = 0.007;
  constexpr int kSegments = 48;

  // The inner cone is the outer one moved kWall along its inward normal.
  const Vector2d cone_dir = Vector2d(kNeck - kBase, kShoulder).normalized();
  const Vector2d cone_in(-cone_dir.y(), cone_dir.x());  // toward the axis
  const Vector2d q =
      Vector2d(kBase, 0) + kWall * cone_in;  // a point of the inner cone line
  auto inner_cone_at_z = [&](double z) {
    return q + cone_dir * ((z - q.y()) / cone_dir.y());
  };
  auto inner_cone_at_r = [&](double r) {
    return q + cone_dir * ((r - q.x()) / cone_dir.x());
  };

  const std::vector<Corner> corners = {
      {{0, 0}},
      {{kBase, 0}, 0.010},                   // rounded base
      {{kNeck, kShoulder}, 0.012},           // shoulder
      {{kNeck, kTop - kLipHeight}, 0.0006},  // under the lip
      {{kNeck + kLipOut, kTop - kLipHeight}, 0.0008},
      {{kNeck + kLipOut, kTop}, 0.0012},        // the lip's top edge
      {{kNeck - kWall, kTop}, 0.0008},          // inner edge of the mouth
      {inner_cone_at_r(kNeck - kWall), 0.010},  // inner shoulder
      {inner_cone_at_z(kBottom), 0.008},        // inner base
      {{0, kBottom}}};
  const std::vector<Vector2d> p = Filleted(corners, 0.012, M_PI / 16);
  TriangleMesh m;
  const Grid g = AddRings(&m, RevolveRings(p, kSegments));
  AddBands(&m, g);
  AddStartPole(&m, g.front(), Vector3d::Zero());
  AddEndPole(&m, g.back(), Vector3d(0, 0, kBottom));
  return m;
}

// ---------------------------------------------------------------------------------------------
// Model airplane: a fuselage of revolution about a line parallel to x, with
// wings, tail plane and a vertical fin lofted from tapered airfoil sections and
// stitched into holes in the fuselage.

constexpr double kFuselageR = 0.025;
constexpr double kAxisZ = kFuselageR;  // the belly touches the table
constexpr double kNoseStart = 0.140, kNoseTip = 0.200;
constexpr double kTaperStart = -0.060, kTailEnd = -0.190, kTailTip = -0.200;
constexpr double kTailR = 0.007;

double FuselageRadius(double x) {
  if (x >= kNoseStart) {
    const double t = (x - kNoseStart) / (kNoseTip - kNoseStart);
    return kFuselageR * std::sqrt(std::max(0.0, 1 - t * t));
  }
  if (x >= kTaperStart) return kFuselageR;
  if (x >= kTailEnd)
    return Lerp(kTailR, kFuselageR, (x - kTailEnd) / (kTaperStart - kTailEnd));
  const double t = (kTailEnd - x) / (kTailEnd - kTailTip);
  return kTailR * std::sqrt(std::max(0.0, 1 - t * t));
}

// A point of an airfoil section loop: chord fraction from the leading edge, and
// side (+1, -1).
struct FoilPoint {
  double xi, side;
  double te = 0;  // on the trailing edge: fraction of its half-thickness (side
                  // is then 0)
};

// The loop of a section, counter-clockwise in (chord toward the leading edge,
// thickness): from the leading edge along the + side to the trailing edge, down
// it, back along the - side. It has 2 (n_long + n_short) points to match a hole
// of n_long rows and n_short columns: n_long along each side, n_short / 2
// around each half of the nose, n_short down the trailing edge.
std::vector<FoilPoint> FoilLoop(int n_long, int n_short) {
  constexpr double kNose = 0.06;  // chord fraction of the nose points
  std::vector<FoilPoint> loop;
  const int half = n_short / 2;
  for (int k = 0; k < half; ++k)
    loop.push_back({kNose * std::pow(double(k) / half, 2), 1});
  for (int k = 0; k < n_long; ++k)
    loop.push_back({kNose + (1 - kNose) * k / n_long, 1});
  for (int k = 0; k < n_short; ++k)
    loop.push_back({1, 0, 1 - 2.0 * k / n_short});
  for (int k = 0; k < n_long; ++k)
    loop.push_back({1 - (1 - kNose) * k / n_long, -1});
  for (int k = 0; k < half; ++k)
    loop.push_back({kNose * std::pow(1 - double(k) / half, 2), -1});
  return loop;
}

// Half-thickness of the airfoil as a fraction of its maximum: an elliptical
// nose to 30 % chord, then a straight taper to a blunt trailing edge of 20 %.
double FoilThickness(double xi) {
  constexpr double kMax = 0.3, kTrailing = 0.2;
  if (xi < kMax)
    return std::sqrt(std::max(0.0, 1 - std::pow(1 - xi / kMax, 2)));
  return Lerp(1.0, kTrailing, (xi - kMax) / (1 - kMax));
}

// A tapered wing-like part: planform linear from root to tip.
struct Surface {
  double root_le_x, root_chord, root_half_thickness;
  double tip_le_x, tip_chord, tip_half_thickness;
  double tip_span;  // distance of the tip from the fuselage axis
  int stations;
  // Maps (x, thickness coordinate, span coordinate) to the model frame, with
  // (chord toward the leading edge = +x) x (thickness) = the span direction.
  std::function<Vector3d(double, double, double)> place;
};

// The part as an open stack of rings from its root (fitted kGap off the
// fuselage) to its closed tip; returns the mesh and the root ring's vertex
// indices.
TriangleMesh Loft(const Surface& s, int n_long, int n_short,
                  std::vector<int>* root) {
  constexpr double kGap = 0.002;
  const std::vector<FoilPoint> loop = FoilLoop(n_long, n_short);
  double root_span = 0;  // the root's farthest point from the axis
  std::vector<Ring> rings;
  for (int k = 0; k <= s.stations; ++k) {
    const double eta = double(k) / s.stations;
    const double le = Lerp(s.root_le_x, s.tip_le_x, eta);
    const double chord = Lerp(s.root_chord, s.tip_chord, eta);
    const double h = Lerp(s.root_half_thickness, s.tip_half_thickness, eta);
    Ring ring;
    for (const FoilPoint& f : loop) {
      const double x = le - f.xi * chord;
      const double t = f.side != 0 ? f.side * h * FoilThickness(f.xi)
                                   : f.te * h * FoilThickness(1);
      double span;
      if (k == 0) {
        const double r = FuselageRadius(x);
        span = std::sqrt(std::max(0.0, r * r - t * t)) + kGap;
        root_span = std::max(root_span, span);
      } else {
        span = Lerp(root_span, s.tip_span, eta);
      }
      ring.push_back(s.place(x, t, span));
    }
    rings.push_back(ring);
  }
  TriangleMesh m;
  const Grid g = AddRings(&m, rings);
  AddBands(&m, g);
  AddEndPole(&m, g.back(), Mean(m, g.back()));
  *root = g.front();
  return m;
}

TriangleMesh Airplane() {
  constexpr int kSides =
      40;  // around the fuselage; column 0 at +y, 10 on top, 20 at -y
  // Stations along x, tail to nose: fine (5 mm) where parts attach, coarse
  // elsewhere.
  std::vector<double> xs;
  for (int k = 5; k >= 1; --k)
    xs.push_back(kTailEnd - (kTailEnd - kTailTip) * std::sin(M_PI / 2 * k / 6));
  for (int k = 0; k <= 12; ++k)
    xs.push_back(kTailEnd + 0.005 * k);  // to -0.130
  for (double x : {-0.115, -0.100, -0.085, -0.070, kTaperStart, -0.045})
    xs.push_back(x);
  for (int k = 0; k <= 20; ++k) xs.push_back(-0.030 + 0.005 * k);  // to 0.070
  for (double x : {0.085, 0.100, 0.115, 0.130}) xs.push_back(x);
  for (int k = 0; k <= 7; ++k) {
    xs.push_back(kNoseStart +
                 (kNoseTip - kNoseStart) * std::sin(M_PI / 2 * k / 8));
  }
  std::vector<Ring> rings;
  for (double x : xs) {
    const double r = FuselageRadius(x);
    Ring ring;
    for (int j = 0; j < kSides; ++j) {
      const double b = 2 * M_PI * j /
                       kSides;  // from +y toward +z: counter-clockwise about +x
      ring.emplace_back(x, r * std::cos(b), kAxisZ + r * std::sin(b));
    }
    rings.push_back(ring);
  }
  auto row_at = [&](double x) {
    for (size_t i = 0; i < xs.size(); ++i) {
      if (std::abs(xs[i] - x) < 1e-9) return static_cast<int>(i);
    }
    throw std::logic_error("Airplane: no station at a hole edge");
  };
  auto hole = [&](double x_aft, double x_fore, int centre_col, int cols) {
    const int r0 = row_at(x_aft);
    return Hole{r0, row_at(x_fore) - r0, centre_col - cols / 2, cols};
  };
  // Parts: the x range of their holes, their planform and their place in the
  // model frame.
  auto wing_side = [](double sign) {
    return [sign](double x, double t, double span) {
      return Vector3d(x, sign * span, kAxisZ - sign * t);
    };
  };
  struct Part {
    Hole hole;
    Surface surface;
  };
  const std::vector<Part> parts = {
      {hole(-0.025, 0.065, 0, 4),
       {0.060, 0.080, 0.005, 0.045, 0.040, 0.0025, 0.180, 10, wing_side(1)}},
      {hole(-0.025, 0.065, 20, 4),
       {0.060, 0.080, 0.005, 0.045, 0.040, 0.0025, 0.180, 10, wing_side(-1)}},
      {hole(-0.185, -0.140, 0, 6),
       {-0.142, 0.040, 0.003, -0.160, 0.022, 0.0015, 0.070, 6, wing_side(1)}},
      {hole(-0.185, -0.140, 20, 6),
       {-0.142, 0.040, 0.003, -0.160, 0.022, 0.0015, 0.070, 6, wing_side(-1)}},
      {hole(-0.185, -0.135, 10, 6),
       {-0.138, 0.044, 0.003, -0.175, 0.020, 0.0015, 0.075, 7,
        [](double x, double t, double span) {
          return Vector3d(x, t, kAxisZ + span);
        }}},
  };
  TriangleMesh m;
  const Grid g = AddRings(&m, rings);
  AddBands(&m, g, [&](int i, int j) {
    return std::any_of(parts.begin(), parts.end(), [&](const Part& p) {
      return p.hole.Contains(i, j, kSides);
    });
  });
  AddStartPole(&m, g.front(), Vector3d(kTailTip, 0, kAxisZ));
  AddEndPole(&m, g.back(), Vector3d(kNoseTip, 0, kAxisZ));
  for (const Part& p : parts) {
    std::vector<int> root;
    const TriangleMesh part = Loft(p.surface, p.hole.rows, p.hole.cols, &root);
    const int base = Merge(&m, part);
    Stitch(&m, HoleRim(g, p.hole), Shifted(root, base));
  }
  RemoveUnusedVertices(&m);
  return m;
}

}  // namespace
}  // namespace internal

TriangleMesh MugMesh() { return internal::Mug(); }
TriangleMesh PhoneMesh() { return internal::Phone(); }
TriangleMesh FlaskMesh() { return internal::Flask(); }
TriangleMesh AirplaneMesh() { return internal::Airplane(); }

const std::vector<std::string>& ObjectMeshNames() {
  static const std::vector<std::string> kNames = {"mug", "phone", "flask",
                                                  "airplane"};
  return kNames;
}

TriangleMesh ObjectMesh(const std::string& name) {
  if (name == "mug") return MugMesh();
  if (name == "phone") return PhoneMesh();
  if (name == "flask") return FlaskMesh();
  if (name == "airplane") return AirplaneMesh();
  throw std::invalid_argument("ObjectMesh: unknown object '" + name +
                              "'; expected mug, phone, flask or airplane");
}

}  // namespace model
