#include "sim/scene_generator.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "model/overloaded.h"
#include "model/pose.h"
#include "sim/random.h"

namespace sim {
namespace internal {
namespace {

// The table (frame T: top at z = 0, centred on the origin; the camera is on the -x side). The
// "floor" kind uses a smaller one so that the floor shows around it.
constexpr double kTableDepth = 0.9;  // along x
constexpr double kTableWidth = 1.4;  // along y
constexpr double kFloorTableDepth = 0.7;
constexpr double kFloorTableWidth = 1.0;
constexpr double kTableThickness = 0.04;
// Footprints stay this far inside the table's edges.
constexpr double kTableMargin = 0.03;
// The camera looks at a point this close to the table centre (each of x, y) ...
constexpr double kTargetJitter = 0.05;
// ... from an azimuth within this of the -x direction.
constexpr double kMaxAzimuth = M_PI / 4;
// Object footprints are centred within this half-size rectangle around the look-at point (shrunk
// in proportion for cameras nearer than kRegionDistance, so that near views can hold them).
constexpr double kRegionX = 0.2;
constexpr double kRegionY = 0.25;
constexpr double kRegionDistance = 0.6;
// Object bounding boxes project at least this many pixels inside the image border.
constexpr double kImageMargin = 4;
// Positions tried per object before the whole scene is drawn again.
constexpr int kPlaceTries = 40;
// "touching": the largest footprint gap between an object and the one it is placed against.
constexpr double kMaxTouchGap = 0.005;
// "wide": the smallest footprint gap between objects.
constexpr double kWideGap = 0.005;
// "laser": the scan's angular half-ranges about the look direction, and its grid steps.
constexpr double kLaserHalfAzimuth = 35 * M_PI / 180;
constexpr double kLaserHalfElevation = 28 * M_PI / 180;
constexpr double kLaserMinStep[2] = {0.2 * M_PI / 180, 0.3 * M_PI / 180};  // azimuth, elevation
constexpr double kLaserMaxStep[2] = {0.4 * M_PI / 180, 0.6 * M_PI / 180};
// "laser": an object needs this fraction of min_visible_pixels returns (the scan is sparser).
constexpr int kLaserVisibleDivisor = 5;

enum class Kind {
  kTabletop,
  kNearFar,
  kWorldFrame,
  kNoTable,
  kFloor,
  kTouching,
  kStacked,
  kLaser,
  kWide
};

Kind KindOf(const std::string& name) {
  const auto& all = SceneKinds();
  const auto it = std::find(all.begin(), all.end(), name);
  if (it == all.end())
    throw std::invalid_argument("GenerateScene: unknown scene kind '" + name + "'");
  return static_cast<Kind>(it - all.begin());
}

// What a scene kind fixes: the camera's ranges, the table, the gap, the object draws.
struct Setup {
  Kind kind = Kind::kTabletop;
  double min_distance, max_distance, min_elevation, max_elevation;
  double table_depth = kTableDepth, table_width = kTableWidth;
  double min_gap;
  bool wide;
};

Setup SetupFor(const GeneratorOptions& o) {
  const double deg = M_PI / 180;
  Setup s{KindOf(o.scene), o.min_distance, o.max_distance, o.min_elevation, o.max_elevation,
          kTableDepth,     kTableWidth,    o.min_gap,      o.wide_sizes};
  const auto camera = [&](double min_distance, double max_distance, double min_elevation_deg,
                          double max_elevation_deg) {
    s.min_distance = min_distance;
    s.max_distance = max_distance;
    s.min_elevation = min_elevation_deg * deg;
    s.max_elevation = max_elevation_deg * deg;
  };
  switch (s.kind) {
    case Kind::kNearFar:
      s.min_distance = 0.4;
      s.max_distance = 1.5;
      break;
    case Kind::kFloor:
      camera(0.9, 1.6, 25, 55);
      s.table_depth = kFloorTableDepth;
      s.table_width = kFloorTableWidth;
      break;
    case Kind::kLaser:
      camera(0.6, 1.5, 20, 60);
      break;
    case Kind::kWide:
      s.wide = true;
      s.min_gap = std::min(s.min_gap, kWideGap);
      break;
    default:
      break;
  }
  return s;
}

Eigen::Isometry3d Pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Eigen::Matrix3d RotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }
Eigen::Matrix3d RotY(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }
Eigen::Matrix3d RotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }

model::Primitive Prim(const std::string& name, const model::Shape& shape,
                      const Eigen::Matrix3d& R_OP, const Eigen::Vector3d& p_OP) {
  model::Primitive p{name, shape, Pose(R_OP, p_OP), std::nullopt, std::nullopt};
  return p;
}

// An object built in its own frame O: z up, the table top at z = 0, the centre of its footprint
// rectangle (half sizes hx, hy along O's x and y; it contains the object's projection on the
// table) at the origin. The rectangle's ±x sides touch the projection on O's x axis (y = 0), and
// so do its ±y sides on the y axis unless only_x_exact.
struct LocalObject {
  model::SceneObject object;
  double hx = 0, hy = 0;
  bool only_x_exact = false;
};

// A cone's radius and height: r 0.02-0.05, h 0.05-0.2, or (wide) the half angle in [8, 60] deg,
// r 0.01-0.1 and h 0.04-0.25.
std::pair<double, double> ConeSize(bool wide, Random& random) {
  if (!wide) {
    const double r = random.Uniform(0.02, 0.05), h = random.Uniform(0.05, 0.2);
    return {r, h};
  }
  const double alpha = random.Uniform(8 * M_PI / 180, 60 * M_PI / 180), t = std::tan(alpha);
  const double h = random.Uniform(std::max(0.04, 0.01 / t), std::min(0.25, 0.1 / t));
  return {h * t, h};
}

LocalObject MakeObject(const std::string& kind, bool wide, Random& random) {
  LocalObject o;
  auto& prims = o.object.primitives;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  if (kind == "sphere") {
    const double r = wide ? random.Uniform(0.015, 0.07) : random.Uniform(0.02, 0.05);
    prims.push_back(Prim("sphere", model::Sphere(r), I, {0, 0, r}));
    o.hx = o.hy = r;
    o.object.material = "rubber";
  } else if (kind == "cylinder" || kind == "lying_cylinder") {
    double r, h;
    if (wide) {
      r = random.Uniform(0.01, 0.12);
      h = random.Uniform(0.03, 0.3);
    } else {
      r = random.Uniform(0.02, 0.05);
      h = random.Uniform(0.05, 0.2);
    }
    if (kind == "cylinder") {
      prims.push_back(Prim("body", model::Cylinder(r, h), I, {0, 0, h / 2}));
      o.hx = o.hy = r;
    } else {  // axis along O's x
      prims.push_back(Prim("body", model::Cylinder(r, h), RotY(M_PI / 2), {0, 0, r}));
      o.hx = h / 2;
      o.hy = r;
    }
    o.object.material = "metal";
  } else if (kind == "cone") {
    const auto [r, h] = ConeSize(wide, random);
    prims.push_back(Prim("body", model::Cone(r, h), I, {0, 0, h / 2}));
    o.hx = o.hy = r;
    o.object.material = "plastic";
  } else if (kind == "lying_cone") {
    // On its side: the apex and the base rim's lowest point touch the table, so one generator
    // line lies on it and the axis rises from the apex at the half angle theta.
    const auto [r, h] = ConeSize(wide, random);
    const double theta = std::atan2(r, h), slant = std::hypot(r, h);
    const Eigen::Vector3d a(std::cos(theta), 0, std::sin(theta));  // apex -> base centre
    // The footprint spans x in [x_min, slant] from the apex: past 45 deg the rim reaches behind it.
    const double x_min = std::min(0.0, slant * std::cos(2 * theta));
    const Eigen::Vector3d p_apex(-(slant + x_min) / 2, 0, 0);
    prims.push_back(Prim("body", model::Cone(r, h),
                         model::RotationFromZX(-a, Eigen::Vector3d::UnitY()),
                         p_apex + 0.5 * h * a));
    o.hx = (slant - x_min) / 2;
    o.hy = r;
    o.only_x_exact = true;
    o.object.material = "plastic";
  } else if (kind == "box") {
    const double lo = 0.03, hi = wide ? 0.25 : 0.15;
    const Eigen::Vector3d size(random.Uniform(lo, hi), random.Uniform(lo, hi),
                               random.Uniform(lo, hi));
    // Which of the box's axes points up, and which way.
    const int up = random.UniformInt(0, 2);
    Eigen::Matrix3d R = up == 0 ? RotY(-M_PI / 2) : up == 1 ? RotX(M_PI / 2) : I;
    if (random.UniformInt(0, 1) == 1) R = RotX(M_PI) * R;
    const Eigen::Vector3d extent = R.cwiseAbs() * size;
    prims.push_back(Prim("box", model::Box(size), R, {0, 0, extent.z() / 2}));
    o.hx = extent.x() / 2;
    o.hy = extent.y() / 2;
    o.object.material = "wood";
  } else if (kind == "mug") {
    // data/models/mug.yaml (r 0.04, h 0.1, handle at +x) scaled in radius and height.
    const double r = wide ? random.Uniform(0.025, 0.06) : random.Uniform(0.03, 0.045);
    const double h = wide ? random.Uniform(0.06, 0.15) : random.Uniform(0.07, 0.12);
    const double sr = r / 0.04, sh = h / 0.1;
    const Eigen::Vector3d handle(0.0375 * sr, 0.016 * sr, 0.06 * sh);
    const double shift = -handle.x() / 2;
    prims.push_back(Prim("body", model::Cylinder(r, h), I, {shift, 0, h / 2}));
    prims.push_back(
        Prim("handle", model::Box(handle), I, {shift + r + handle.x() / 2, 0, 0.056 * sh}));
    o.hx = r + handle.x() / 2;
    o.hy = r;
    o.only_x_exact = true;
    o.object.material = "glass";
  } else if (kind == "flask") {
    // data/models/flask.yaml (a cone body, a cylinder neck, 0.18 m tall) scaled; the wide draws
    // scale radius and height apart so that bodies run from steep to shallow.
    const double sr = wide ? random.Uniform(0.5, 1.5) : random.Uniform(0.7, 1.0);
    const double sh = wide ? random.Uniform(0.5, 1.3) : random.Uniform(0.6, 1.1);
    prims.push_back(Prim("body", model::Cone(0.051 * sr, 0.175 * sh), I, {0, 0, 0.0875 * sh}));
    prims.push_back(Prim("neck", model::Cylinder(0.018 * sr, 0.055 * sh), I, {0, 0, 0.1525 * sh}));
    o.hx = o.hy = 0.051 * sr;
    o.object.material = "glass";
  } else {
    throw std::invalid_argument("GenerateScene: unknown kind '" + kind + "'");
  }
  if (wide) {
    const auto& materials = FrictionMaterials();
    o.object.material = materials[random.UniformInt(0, static_cast<int>(materials.size()) - 1)];
  }
  return o;
}

// An oriented rectangle on the table: centre c, unit axis u (v is u turned by +90 deg), half sizes.
struct Footprint {
  Eigen::Vector2d c, u;
  double hx, hy;
};

Footprint MakeFootprint(double x, double y, double yaw, double hx, double hy) {
  return {Eigen::Vector2d(x, y), Eigen::Vector2d(std::cos(yaw), std::sin(yaw)), hx, hy};
}

// Half width of the rectangle's projection on the unit axis n.
double Reach(const Footprint& f, const Eigen::Vector2d& n) {
  const Eigen::Vector2d v(-f.u.y(), f.u.x());
  return f.hx * std::abs(f.u.dot(n)) + f.hy * std::abs(v.dot(n));
}

// True when some axis of either rectangle separates them by at least `gap`; then their Euclidean
// distance is at least `gap` too (projection never lengthens a distance). Conservative near
// corners.
bool Separated(const Footprint& a, const Footprint& b, double gap) {
  for (const Eigen::Vector2d& n :
       {a.u, Eigen::Vector2d(-a.u.y(), a.u.x()), b.u, Eigen::Vector2d(-b.u.y(), b.u.x())}) {
    if (std::abs((a.c - b.c).dot(n)) - Reach(a, n) - Reach(b, n) >= gap) return true;
  }
  return false;
}

bool SeparatedFromAll(const Footprint& f, const std::vector<Footprint>& placed, double gap) {
  return std::all_of(placed.begin(), placed.end(),
                     [&](const Footprint& g) { return Separated(f, g, gap); });
}

// True when rectangle `inner` lies inside rectangle `outer`, `margin` from its edges.
bool Inside(const Footprint& inner, const Footprint& outer, double margin) {
  for (const Eigen::Vector2d& n : {outer.u, Eigen::Vector2d(-outer.u.y(), outer.u.x())}) {
    const double half = n == outer.u ? outer.hx : outer.hy;
    if (std::abs((inner.c - outer.c).dot(n)) + Reach(inner, n) > half - margin) return false;
  }
  return true;
}

bool OnTable(const Footprint& f, const Setup& s) {
  return std::abs(f.c.x()) + Reach(f, Eigen::Vector2d::UnitX()) <=
             s.table_depth / 2 - kTableMargin &&
         std::abs(f.c.y()) + Reach(f, Eigen::Vector2d::UnitY()) <= s.table_width / 2 - kTableMargin;
}

// The half sizes of the primitive's box in its frame P (a bounding box for the round shapes).
Eigen::Vector3d HalfBox(const model::Shape& shape) {
  return std::visit(
      model::Overloaded{[](const model::Sphere& s) -> Eigen::Vector3d {
                          return Eigen::Vector3d::Constant(s.radius());
                        },
                        [](const model::Cylinder& c) {
                          return Eigen::Vector3d(c.radius(), c.radius(), c.height() / 2);
                        },
                        [](const model::Cone& c) {
                          return Eigen::Vector3d(c.radius(), c.radius(), c.height() / 2);
                        },
                        [](const model::Box& b) -> Eigen::Vector3d { return 0.5 * b.size(); }},
      shape);
}

// Calls f(corner) for every corner of every primitive's box, in the object's frame.
template <typename F>
void ForEachCorner(const model::SceneObject& object, F f) {
  for (const auto& p : object.primitives) {
    const Eigen::Vector3d h = HalfBox(p.shape);
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(),
                                   (c & 4) ? h.z() : -h.z());
      f(p.X_WP * corner);
    }
  }
}

// True when every corner of every primitive's box projects inside the image, margin included.
bool InView(const model::SceneObject& object_T, const Eigen::Isometry3d& X_CT,
            const CameraIntrinsics& K) {
  bool in = true;
  ForEachCorner(object_T, [&](const Eigen::Vector3d& p_T) {
    if (!in) return;
    const Eigen::Vector3d q = X_CT * p_T;
    if (q.z() < 0.1) {
      in = false;
      return;
    }
    const double u = K.fx * q.x() / q.z() + K.cx, v = K.fy * q.y() / q.z() + K.cy;
    if (u < kImageMargin || u > K.width - 1 - kImageMargin || v < kImageMargin ||
        v > K.height - 1 - kImageMargin) {
      in = false;
    }
  });
  return in;
}

void PoseInto(const Eigen::Isometry3d& X_AB, model::SceneObject* object) {
  for (auto& p : object->primitives) {
    p.X_WP = X_AB * p.X_WP;
    // Keep the rotation orthonormal to the last bit the writer checks.
    p.X_WP.linear() = Eigen::Quaterniond(p.X_WP.linear()).normalized().toRotationMatrix();
  }
}

model::SceneObject BoxObstacle(const std::string& name, const std::string& material,
                               const std::string& prim, const Eigen::Vector3d& size,
                               const Eigen::Isometry3d& X_TP) {
  model::SceneObject o;
  o.name = name;
  o.material = material;
  o.primitives.push_back({prim, model::Box(size), X_TP, std::nullopt, std::nullopt});
  return o;
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = "GeneratorOptions: " + message;
  return false;
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// A camera looking at a point near the table centre from the front (-x) side, no roll.
struct View {
  Eigen::Vector3d target;
  double distance, elevation, azimuth;
  Eigen::Isometry3d X_TC;
};

View DrawView(const Setup& s, Random& random) {
  View w;
  w.target = Eigen::Vector3d(random.Uniform(-kTargetJitter, kTargetJitter),
                             random.Uniform(-kTargetJitter, kTargetJitter), 0);
  w.distance = random.Uniform(s.min_distance, s.max_distance);
  w.elevation = random.Uniform(s.min_elevation, s.max_elevation);
  w.azimuth = random.Uniform(-kMaxAzimuth, kMaxAzimuth);
  const Eigen::Vector3d p_TC =
      w.target + w.distance * Eigen::Vector3d(-std::cos(w.elevation) * std::cos(w.azimuth),
                                              -std::cos(w.elevation) * std::sin(w.azimuth),
                                              std::sin(w.elevation));
  Eigen::Matrix3d R_TC;
  R_TC.col(2) = (w.target - p_TC).normalized();
  R_TC.col(0) = R_TC.col(2).cross(Eigen::Vector3d::UnitZ()).normalized();  // no roll
  R_TC.col(1) = R_TC.col(2).cross(R_TC.col(0));
  w.X_TC = Pose(R_TC, p_TC);
  return w;
}

// A uniformly random unit vector.
Eigen::Vector3d RandomDirection(Random& random) {
  for (;;) {
    const Eigen::Vector3d d(random.Normal(), random.Normal(), random.Normal());
    if (d.norm() > 1e-6) return d.normalized();
  }
}

// A rotation whose z axis is `z` (unit), turned by `roll` about it.
Eigen::Matrix3d LookRotation(const Eigen::Vector3d& z, double roll) {
  const Eigen::Vector3d a =
      std::abs(z.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x0 = z.cross(a).normalized(), y0 = z.cross(x0);
  Eigen::Matrix3d R;
  R.col(0) = std::cos(roll) * x0 + std::sin(roll) * y0;
  R.col(1) = z.cross(R.col(0));
  R.col(2) = z;
  return R;
}

// The scene being drawn, in T.
struct Draft {
  model::Scene scene_T;
  std::vector<Footprint> placed;  // objects' and clutter's footprints
  std::vector<std::string> kinds;
  std::vector<std::string> resting_on;
  std::vector<std::string> clutter;
  std::vector<std::string> notes;  // kind-specific parts of the message
};

// Places `local` on the table by random positions around the target; false when none fits.
bool PlaceOnTable(const LocalObject& local, const std::string& kind, const View& view,
                  const Setup& s, const GeneratorOptions& options, Random& random, Draft* d) {
  const Eigen::Isometry3d X_CT = view.X_TC.inverse();
  const double shrink = std::min(1.0, view.distance / kRegionDistance);
  for (int k = 0; k < kPlaceTries; ++k) {
    const double x = view.target.x() + random.Uniform(-kRegionX * shrink, kRegionX * shrink);
    const double y = view.target.y() + random.Uniform(-kRegionY * shrink, kRegionY * shrink);
    const double yaw = random.Uniform(-M_PI, M_PI);
    const Footprint f = MakeFootprint(x, y, yaw, local.hx, local.hy);
    if (!OnTable(f, s)) continue;
    if (!SeparatedFromAll(f, d->placed, s.min_gap)) continue;
    model::SceneObject object_T = local.object;
    PoseInto(Pose(RotZ(yaw), Eigen::Vector3d(x, y, 0)), &object_T);
    if (!InView(object_T, X_CT, options.intrinsics)) continue;
    d->placed.push_back(f);
    d->scene_T.objects.push_back(object_T);
    d->kinds.push_back(kind);
    d->resting_on.push_back("table");
    return true;
  }
  return false;
}

// "touching": places `local` against one of the objects already placed (the first one as
// PlaceOnTable does), its footprint's x end facing a side of that object's footprint at a gap
// of 0-5 mm along the line through both centres, where both projections reach their
// rectangles, so that the footprints' distance is the gap.
bool PlaceTouching(const LocalObject& local, const std::string& kind,
                   const std::vector<bool>& only_x, const View& view, const Setup& s,
                   const GeneratorOptions& options, Random& random, Draft* d) {
  const int n = static_cast<int>(d->scene_T.objects.size());
  const Eigen::Isometry3d X_CT = view.X_TC.inverse();
  for (int k = 0; k < kPlaceTries; ++k) {
    const int j = random.UniformInt(0, n - 1);
    const Footprint& g = d->placed[j];
    const int side = random.UniformInt(0, only_x[j] ? 1 : 3);
    const Eigen::Vector2d v(-g.u.y(), g.u.x());
    const Eigen::Vector2d dir = side == 0   ? g.u
                                : side == 1 ? Eigen::Vector2d(-g.u)
                                : side == 2 ? v
                                            : Eigen::Vector2d(-v);
    const double reach = side < 2 ? g.hx : g.hy;
    const double gap = random.Uniform(0, kMaxTouchGap);
    const double yaw = std::atan2(dir.y(), dir.x()) + (random.UniformInt(0, 1) ? M_PI : 0);
    const Eigen::Vector2d c = g.c + (reach + local.hx + gap) * dir;
    const Footprint f = MakeFootprint(c.x(), c.y(), yaw, local.hx, local.hy);
    if (!OnTable(f, s)) continue;
    bool clear = true;
    for (int i = 0; i < n && clear; ++i) clear = i == j || Separated(f, d->placed[i], 0);
    if (!clear) continue;
    model::SceneObject object_T = local.object;
    PoseInto(Pose(RotZ(yaw), Eigen::Vector3d(c.x(), c.y(), 0)), &object_T);
    if (!InView(object_T, X_CT, options.intrinsics)) continue;
    d->placed.push_back(f);
    d->scene_T.objects.push_back(object_T);
    d->kinds.push_back(kind);
    d->resting_on.push_back("table");
    d->notes.push_back(object_T.name + " " + Fixed(gap * 1000, 1) + " mm from " +
                       d->scene_T.objects[j].name);
    return true;
  }
  return false;
}

// "stacked": a box lying on the table and a box or upright cylinder standing on its top face,
// its footprint inside the top's, 5 mm from the edges.
bool PlaceStack(const View& view, const Setup& s, const GeneratorOptions& options, Random& random,
                Draft* d) {
  LocalObject lower;
  const Eigen::Vector3d size(random.Uniform(0.08, 0.2), random.Uniform(0.08, 0.2),
                             random.Uniform(0.03, 0.1));
  lower.object.primitives.push_back(
      Prim("box", model::Box(size), Eigen::Matrix3d::Identity(), {0, 0, size.z() / 2}));
  lower.object.material = "wood";
  lower.object.name = "box_0";
  lower.hx = size.x() / 2;
  lower.hy = size.y() / 2;
  const std::string upper_kind = random.UniformInt(0, 1) ? "cylinder" : "box";
  LocalObject upper = MakeObject(upper_kind, s.wide, random);
  upper.object.name = upper_kind + "_1";
  if (!PlaceOnTable(lower, "box", view, s, options, random, d)) return false;
  const Footprint& base = d->placed.back();
  const double yaw0 = std::atan2(base.u.y(), base.u.x());
  for (int k = 0; k < kPlaceTries; ++k) {
    const Eigen::Vector2d c =
        base.c + random.Uniform(-0.5, 0.5) * base.hx * base.u +
        random.Uniform(-0.5, 0.5) * base.hy * Eigen::Vector2d(-base.u.y(), base.u.x());
    const double yaw = yaw0 + random.Uniform(-M_PI, M_PI);
    const Footprint f = MakeFootprint(c.x(), c.y(), yaw, upper.hx, upper.hy);
    if (!Inside(f, base, 0.005)) continue;
    model::SceneObject object_T = upper.object;
    PoseInto(Pose(RotZ(yaw), Eigen::Vector3d(c.x(), c.y(), size.z())), &object_T);
    if (!InView(object_T, view.X_TC.inverse(), options.intrinsics)) continue;
    d->scene_T.objects.push_back(object_T);
    d->kinds.push_back(upper_kind);
    d->resting_on.push_back("box_0");
    d->notes.push_back(object_T.name + " stands on box_0's top face (" + Fixed(size.z(), 3) +
                       " m above the table)");
    return true;
  }
  return false;
}

// "floor": the table's legs, the floor 0.6-0.8 m below the top and one or two boxes on it.
void AddFloor(const Setup& s, Random& random, Draft* d) {
  const double drop = random.Uniform(0.6, 0.8);
  model::SceneObject& table = d->scene_T.obstacles.front();
  const double leg = drop - kTableThickness;
  for (int i = 0; i < 4; ++i) {
    const double x = (i & 1 ? 1 : -1) * (s.table_depth / 2 - 0.05);
    const double y = (i & 2 ? 1 : -1) * (s.table_width / 2 - 0.05);
    table.primitives.push_back(
        {"leg_" + std::to_string(i), model::Box(Eigen::Vector3d(0.04, 0.04, leg)),
         Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, y, -kTableThickness - leg / 2)),
         std::nullopt, std::nullopt});
  }
  d->scene_T.obstacles.push_back(
      BoxObstacle("floor", "stone", "ground", Eigen::Vector3d(8, 8, 0.05),
                  Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -drop - 0.025))));
  const Footprint under =
      MakeFootprint(0, 0, 0, s.table_depth / 2, s.table_width / 2);  // the table's
  std::vector<Footprint> boxes;
  const int count = random.UniformInt(1, 2);
  for (int k = 0; k < 20 && static_cast<int>(boxes.size()) < count; ++k) {
    const Eigen::Vector3d size(random.Uniform(0.15, 0.4), random.Uniform(0.15, 0.4),
                               random.Uniform(0.1, 0.35));
    const double x = random.Uniform(-1.3, 1.3), y = random.Uniform(-1.5, 1.5);
    const double yaw = random.Uniform(-M_PI, M_PI);
    const Footprint f = MakeFootprint(x, y, yaw, size.x() / 2, size.y() / 2);
    if (!Separated(f, under, 0.1) || !SeparatedFromAll(f, boxes, 0.05)) continue;
    const std::string name = "floor_box_" + std::to_string(boxes.size());
    d->scene_T.obstacles.push_back(BoxObstacle(
        name, "wood", "box", size, Pose(RotZ(yaw), Eigen::Vector3d(x, y, -drop + size.z() / 2))));
    d->clutter.push_back(name);
    boxes.push_back(f);
  }
  d->notes.push_back("floor " + Fixed(drop, 3) + " m below the table top");
}

// The large box at the table's back edge and the flat item among the objects.
void AddClutter(const View& view, const Setup& s, Random& random, Draft* d) {
  // A large box (one side > 0.4 m: too large to grasp) standing at the table's back edge.
  const Eigen::Vector3d size(random.Uniform(0.12, 0.2), random.Uniform(0.42, 0.6),
                             random.Uniform(0.25, 0.4));
  for (int k = 0; k < 10; ++k) {
    const double x = s.table_depth / 2 - size.x() / 2;
    const double y =
        random.Uniform(-(s.table_width - size.y()) / 2, (s.table_width - size.y()) / 2);
    const Footprint f = MakeFootprint(x, y, 0, size.x() / 2, size.y() / 2);
    if (SeparatedFromAll(f, d->placed, s.min_gap)) {
      d->scene_T.obstacles.push_back(
          BoxObstacle("large_box", "wood", "box", size,
                      Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, y, size.z() / 2))));
      d->clutter.push_back("large_box");
      d->placed.push_back(f);  // the flat item keeps clear of it too
      break;
    }
  }
  // A thin flat item (2-4 mm: below a 5 mm height filter above the support plane) lying on the
  // table among the objects, never under one nor in the large box.
  const Eigen::Vector3d sheet(random.Uniform(0.08, 0.2), random.Uniform(0.06, 0.15),
                              random.Uniform(0.002, 0.004));
  for (int k = 0; k < 20; ++k) {
    const double x = view.target.x() + random.Uniform(-kRegionX, kRegionX);
    const double y = view.target.y() + random.Uniform(-kRegionY, kRegionY);
    const double yaw = random.Uniform(-M_PI, M_PI);
    const Footprint f = MakeFootprint(x, y, yaw, sheet.x() / 2, sheet.y() / 2);
    if (OnTable(f, s) && SeparatedFromAll(f, d->placed, s.min_gap)) {
      d->scene_T.obstacles.push_back(
          BoxObstacle("flat_item", "plastic", "sheet", sheet,
                      Pose(RotZ(yaw), Eigen::Vector3d(x, y, sheet.z() / 2))));
      d->clutter.push_back("flat_item");
      break;
    }
  }
}

// "no_table": one object alone, the camera anywhere on a sphere around its box's centre, looking
// at it with a random roll. T is the object's own frame O.
bool DrawAlone(const GeneratorOptions& options, Random& random, Draft* d, View* view) {
  const std::string kind =
      options.kinds[random.UniformInt(0, static_cast<int>(options.kinds.size()) - 1)];
  LocalObject local = MakeObject(kind, options.wide_sizes, random);
  local.object.name = kind + "_0";
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  ForEachCorner(local.object, [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  });
  view->target = (lo + hi) / 2;
  const Eigen::Vector3d z = RandomDirection(random);
  view->distance = random.Uniform(0.35, 0.9);
  const double roll = random.Uniform(-M_PI, M_PI);
  view->elevation = std::asin(std::clamp(-z.z(), -1.0, 1.0));
  view->azimuth = std::atan2(z.y(), z.x());
  view->X_TC = Pose(LookRotation(z, roll), view->target - view->distance * z);
  if (!InView(local.object, view->X_TC.inverse(), options.intrinsics)) return false;
  d->scene_T.objects.push_back(local.object);
  d->kinds.push_back(kind);
  d->resting_on.push_back("");
  return true;
}

// "laser": the scan's rays in the look-at frame L (z forward, x right, y down, as C), row by row
// from the top, each row left to right.
std::vector<Eigen::Vector3d> LaserRays(double azimuth_step, double elevation_step, int* columns,
                                       int* rows) {
  *columns = static_cast<int>(std::floor(2 * kLaserHalfAzimuth / azimuth_step)) + 1;
  *rows = static_cast<int>(std::floor(2 * kLaserHalfElevation / elevation_step)) + 1;
  std::vector<Eigen::Vector3d> rays;
  rays.reserve(static_cast<size_t>(*columns) * *rows);
  for (int i = 0; i < *rows; ++i) {
    const double e = kLaserHalfElevation - i * elevation_step;
    for (int j = 0; j < *columns; ++j) {
      const double a = -kLaserHalfAzimuth + j * azimuth_step;
      rays.emplace_back(std::cos(e) * std::sin(a), -std::sin(e), std::cos(e) * std::cos(a));
    }
  }
  return rays;
}

// One scene drawn from `random`; false (and *why) when a placement or visibility check failed.
bool TryScene(const GeneratorOptions& options, const Setup& s, Random& random, GeneratedScene* out,
              std::string* why) {
  Draft d;
  d.scene_T.frame = "table";
  View view;
  if (s.kind == Kind::kNoTable) {
    if (!DrawAlone(options, random, &d, &view)) {
      *why = "the object is not inside the image";
      return false;
    }
  } else {
    view = DrawView(s, random);
    if (s.kind == Kind::kStacked && !PlaceStack(view, s, options, random, &d)) {
      *why = "no free place in view for the stack";
      return false;
    }
    int lo = options.min_objects, hi = options.max_objects;
    if (s.kind == Kind::kStacked) {
      lo = std::max(0, lo - 2);
      hi = std::max(0, hi - 2);
    } else if (s.kind == Kind::kTouching) {
      lo = std::max(2, lo);
      hi = std::max(2, hi);
    }
    const int first = static_cast<int>(d.scene_T.objects.size());
    const int n = first + random.UniformInt(lo, hi);
    std::vector<bool> only_x;
    for (int i = first; i < n; ++i) {
      const std::string kind =
          options.kinds[random.UniformInt(0, static_cast<int>(options.kinds.size()) - 1)];
      LocalObject local = MakeObject(kind, s.wide, random);
      local.object.name = kind + "_" + std::to_string(i);
      const bool ok = s.kind == Kind::kTouching && i > 0
                          ? PlaceTouching(local, kind, only_x, view, s, options, random, &d)
                          : PlaceOnTable(local, kind, view, s, options, random, &d);
      if (!ok) {
        *why = "no free place in view for " + local.object.name;
        return false;
      }
      only_x.push_back(local.only_x_exact);
    }
    d.scene_T.obstacles.push_back(BoxObstacle(
        "table", "wood", "top", Eigen::Vector3d(s.table_depth, s.table_width, kTableThickness),
        Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -kTableThickness / 2))));
    if (options.clutter) AddClutter(view, s, random, &d);
    if (s.kind == Kind::kFloor) AddFloor(s, random, &d);
  }

  // The sensor frame S the cloud is in (C for the cameras) and its pose in T.
  Eigen::Isometry3d X_TS = view.X_TC;
  OrganizedCloud cloud;
  int min_visible = options.min_visible_pixels;
  std::ostringstream sensor;
  if (s.kind == Kind::kLaser) {
    const double steps[2] = {random.Uniform(kLaserMinStep[0], kLaserMaxStep[0]),
                             random.Uniform(kLaserMinStep[1], kLaserMaxStep[1])};
    const bool level = random.UniformInt(0, 1) == 0;
    Eigen::Matrix3d R_TS;
    if (level) {  // z up, x the look direction made horizontal
      const Eigen::Vector3d z = view.X_TC.linear().col(2);
      R_TS.col(0) = Eigen::Vector3d(z.x(), z.y(), 0).normalized();
      R_TS.col(2) = Eigen::Vector3d::UnitZ();
      R_TS.col(1) = R_TS.col(2).cross(R_TS.col(0));
    } else {
      const Eigen::Vector4d q(random.Normal(), random.Normal(), random.Normal(), random.Normal());
      R_TS = Eigen::Quaterniond(q.normalized()).toRotationMatrix();
    }
    RangeNoise noise;
    noise.enabled = options.noise.enabled;
    noise.sigma = random.Uniform(0.001, 0.003);
    int columns, rows;
    const Eigen::Matrix3d R_SL = R_TS.transpose() * view.X_TC.linear();
    std::vector<Eigen::Vector3d> rays = LaserRays(steps[0], steps[1], &columns, &rows);
    for (auto& r : rays) r = R_SL * r;
    X_TS = Pose(R_TS, view.X_TC.translation());
    cloud = RenderRays(d.scene_T, X_TS, rays, noise, random.Next());
    min_visible = std::max(1, min_visible / kLaserVisibleDivisor);
    out->scan = {steps[0], steps[1], columns, rows, noise.enabled ? noise.sigma : 0.0};
    sensor << "laser " << columns << " x " << rows << " rays at " << Fixed(steps[0] * 180 / M_PI, 3)
           << " x " << Fixed(steps[1] * 180 / M_PI, 3) << " deg, range sigma "
           << Fixed(noise.sigma * 1000, 2) << " mm, frame " << (level ? "level (z up)" : "tilted")
           << ", " << Fixed(view.distance, 3) << " m at " << Fixed(view.elevation * 180 / M_PI, 1)
           << " deg elevation; " << cloud.points.size() << " returns";
  } else {
    const uint64_t noise_seed = random.Next();
    cloud = RenderDepth(d.scene_T, view.X_TC, options.intrinsics, options.noise, noise_seed);
    out->scan = ScanGrid();
    sensor << "camera " << Fixed(view.distance, 3) << " m at "
           << Fixed(view.elevation * 180 / M_PI, 1) << " deg elevation, "
           << Fixed(view.azimuth * 180 / M_PI, 1) << " deg azimuth; " << cloud.CountValid()
           << " of " << cloud.points.size() << " pixels with a return";
  }
  std::vector<int> visible(d.scene_T.objects.size(), 0);
  for (int label : cloud.labels) {
    if (label >= 0 && label < static_cast<int>(visible.size())) ++visible[label];
  }
  for (size_t i = 0; i < visible.size(); ++i) {
    if (visible[i] < min_visible) {
      *why = d.scene_T.objects[i].name + " shows only " + std::to_string(visible[i]) +
             (s.kind == Kind::kLaser ? " returns" : " pixels");
      return false;
    }
  }

  const Eigen::Isometry3d X_ST = X_TS.inverse();
  model::Scene truth_C = d.scene_T;
  truth_C.frame = "sensor";
  for (auto& o : truth_C.objects) PoseInto(X_ST, &o);
  for (auto& o : truth_C.obstacles) PoseInto(X_ST, &o);

  const model::Scene& scene_T = d.scene_T;
  std::ostringstream m;
  m << scene_T.objects.size() << " object" << (scene_T.objects.size() == 1 ? "" : "s") << " (";
  for (size_t i = 0; i < visible.size(); ++i) {
    m << (i ? ", " : "") << scene_T.objects[i].name << " " << visible[i]
      << (s.kind == Kind::kLaser ? " pts" : " px");
  }
  m << "); clutter: ";
  for (size_t i = 0; i < d.clutter.size(); ++i) m << (i ? ", " : "") << d.clutter[i];
  if (d.clutter.empty()) m << "none";
  for (const auto& note : d.notes) m << "; " << note;
  m << "; " << sensor.str();

  for (size_t i = 0; i < truth_C.objects.size() && i < d.resting_on.size(); ++i) {
    if (d.resting_on[i] != "table") truth_C.objects[i].rests_on = d.resting_on[i];
  }
  out->truth_C = std::move(truth_C);
  out->cloud = std::move(cloud);
  out->X_TC = X_TS;
  out->kinds = std::move(d.kinds);
  out->resting_on = std::move(d.resting_on);
  out->visible_pixels = std::move(visible);
  out->message = m.str();
  return true;
}

// "world_frame": moves the scene into a z-up world W where the table top is at height
// U(0, 0.9) m and the table centre 0.5-2 m from W's origin in x and y, turned about z; the cloud
// and truth in W; VIEWPOINT X_WC for even seeds, identity for odd ones.
void MoveToWorld(uint64_t seed, Random& random, GeneratedScene* g) {
  const double height = random.Uniform(0, 0.9);
  const double radius = random.Uniform(0.5, 2), bearing = random.Uniform(-M_PI, M_PI);
  const double yaw = random.Uniform(-M_PI, M_PI);
  const Eigen::Isometry3d X_WT = Pose(
      RotZ(yaw), Eigen::Vector3d(radius * std::cos(bearing), radius * std::sin(bearing), height));
  const Eigen::Isometry3d X_WC = X_WT * g->X_TC;
  for (auto& p : g->cloud.points) {
    if (p.allFinite()) p = (X_WC * p.cast<double>()).cast<float>();
  }
  const bool viewpoint = seed % 2 == 0;
  if (viewpoint) g->cloud.viewpoint = X_WC;
  g->truth_C.frame = "world";
  for (auto& o : g->truth_C.objects) PoseInto(X_WC, &o);
  for (auto& o : g->truth_C.obstacles) PoseInto(X_WC, &o);
  g->X_FS = X_WC;
  g->message += "; world frame: table top at z = " + Fixed(height, 3) + " m, " +
                (viewpoint ? "VIEWPOINT = X_WC" : "VIEWPOINT identity (sensor pose not recorded)");
}

}  // namespace
}  // namespace internal

const std::vector<std::string>& ObjectKinds() {
  static const std::vector<std::string> kKinds = {
      "sphere", "cylinder", "lying_cylinder", "cone", "lying_cone", "box", "mug", "flask"};
  return kKinds;
}

const std::vector<std::string>& SceneKinds() {
  static const std::vector<std::string> kKinds = {"tabletop", "near_far", "world_frame",
                                                  "no_table", "floor",    "touching",
                                                  "stacked",  "laser",    "wide"};
  return kKinds;
}

const std::vector<std::string>& FrictionMaterials() {
  static const std::vector<std::string> kMaterials = {"glass",  "metal", "plastic",
                                                      "rubber", "stone", "wood"};
  return kMaterials;
}

bool GeneratorOptions::IsValid(std::string* error) const {
  using internal::Fail;
  using internal::Num;
  const double deg = M_PI / 180;
  const auto& scenes = SceneKinds();
  if (std::find(scenes.begin(), scenes.end(), scene) == scenes.end()) {
    std::string known;
    for (const auto& a : scenes) known += (known.empty() ? "" : ", ") + a;
    return Fail(error, "scene: unknown scene kind '" + scene + "'; known: " + known);
  }
  if (min_objects < 0 || min_objects > max_objects || max_objects > 6) {
    return Fail(error, "need 0 <= min_objects <= max_objects <= 6; got min_objects " +
                           std::to_string(min_objects) + ", max_objects " +
                           std::to_string(max_objects));
  }
  if (kinds.empty()) return Fail(error, "kinds must not be empty");
  for (const auto& k : kinds) {
    const auto& all = ObjectKinds();
    if (std::find(all.begin(), all.end(), k) == all.end()) {
      std::string known;
      for (const auto& a : all) known += (known.empty() ? "" : ", ") + a;
      return Fail(error, "kinds: unknown kind '" + k + "'; known: " + known);
    }
  }
  if (!(min_distance >= 0.3 && min_distance <= max_distance && max_distance <= 3)) {
    return Fail(error, "need 0.3 <= min_distance <= max_distance <= 3 m; got " + Num(min_distance) +
                           ", " + Num(max_distance));
  }
  if (!(min_elevation >= 10 * deg - 1e-12 && min_elevation <= max_elevation &&
        max_elevation <= 85 * deg + 1e-12)) {
    return Fail(error, "need 10 deg <= min_elevation <= max_elevation <= 85 deg (in rad); got " +
                           Num(min_elevation) + ", " + Num(max_elevation));
  }
  if (!(min_gap >= 0 && min_gap <= 0.1)) {
    return Fail(error, "min_gap must be in [0, 0.1] m; got " + Num(min_gap));
  }
  if (min_visible_pixels < 1) {
    return Fail(error,
                "min_visible_pixels must be >= 1; got " + std::to_string(min_visible_pixels));
  }
  if (max_attempts < 1) {
    return Fail(error, "max_attempts must be >= 1; got " + std::to_string(max_attempts));
  }
  std::string e;
  if (!intrinsics.IsValid(&e) || !noise.IsValid(&e)) return Fail(error, e);
  return true;
}

GeneratedScene GenerateScene(const GeneratorOptions& options, uint64_t seed) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("GenerateScene: " + error);
  const internal::Setup setup = internal::SetupFor(options);
  Random random(seed);
  GeneratedScene out;
  std::string why;
  for (int attempt = 1; attempt <= options.max_attempts; ++attempt) {
    if (internal::TryScene(options, setup, random, &out, &why)) {
      out.scene = options.scene;
      out.attempts = attempt;
      out.message = "seed " + std::to_string(seed) + ", " + options.scene + ": " + out.message +
                    "; scene " + std::to_string(attempt) + " drawn";
      if (setup.kind == internal::Kind::kWorldFrame) internal::MoveToWorld(seed, random, &out);
      return out;
    }
  }
  throw std::runtime_error("GenerateScene: seed " + std::to_string(seed) + ": no scene in " +
                           std::to_string(options.max_attempts) +
                           " attempts passed the placement and visibility checks; last: " + why);
}

}  // namespace sim
