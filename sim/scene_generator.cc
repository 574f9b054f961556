#include "sim/scene_generator.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "model/overloaded.h"
#include "model/pose.h"
#include "sim/random.h"

namespace sim {
namespace internal {
namespace {

// The table (frame T: top at z = 0, centred on the origin; the camera is on the -x side).
constexpr double kTableDepth = 0.9;  // along x
constexpr double kTableWidth = 1.4;  // along y
constexpr double kTableThickness = 0.04;
// Footprints stay this far inside the table's edges.
constexpr double kTableMargin = 0.03;
// The camera looks at a point this close to the table centre (each of x, y) ...
constexpr double kTargetJitter = 0.05;
// ... from an azimuth within this of the -x direction.
constexpr double kMaxAzimuth = M_PI / 4;
// Object footprints are centred within this half-size rectangle around the look-at point.
constexpr double kRegionX = 0.2;
constexpr double kRegionY = 0.25;
// Object bounding boxes project at least this many pixels inside the image border.
constexpr double kImageMargin = 4;
// Positions tried per object before the whole scene is drawn again.
constexpr int kPlaceTries = 40;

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
// table) at the origin.
struct LocalObject {
  model::SceneObject object;
  double hx = 0, hy = 0;
};

LocalObject MakeObject(const std::string& kind, Random& random) {
  LocalObject o;
  auto& prims = o.object.primitives;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  if (kind == "sphere") {
    const double r = random.Uniform(0.02, 0.05);
    prims.push_back(Prim("sphere", model::Sphere(r), I, {0, 0, r}));
    o.hx = o.hy = r;
    o.object.material = "rubber";
  } else if (kind == "cylinder" || kind == "lying_cylinder") {
    const double r = random.Uniform(0.02, 0.05), h = random.Uniform(0.05, 0.2);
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
    const double r = random.Uniform(0.02, 0.05), h = random.Uniform(0.05, 0.2);
    prims.push_back(Prim("body", model::Cone(r, h), I, {0, 0, h / 2}));
    o.hx = o.hy = r;
    o.object.material = "plastic";
  } else if (kind == "lying_cone") {
    // On its side: the apex and the base rim's lowest point touch the table, so one generator
    // line lies on it and the axis rises from the apex at the half angle theta.
    const double r = random.Uniform(0.02, 0.05), h = random.Uniform(0.05, 0.2);
    const double theta = std::atan2(r, h), slant = std::hypot(r, h);
    const Eigen::Vector3d a(std::cos(theta), 0, std::sin(theta));  // apex -> base centre
    const Eigen::Vector3d p_apex(-slant / 2, 0, 0);  // the footprint spans x in [0, slant]
    prims.push_back(Prim("body", model::Cone(r, h),
                         model::RotationFromZX(-a, Eigen::Vector3d::UnitY()),
                         p_apex + 0.5 * h * a));
    o.hx = slant / 2;
    o.hy = r;
    o.object.material = "plastic";
  } else if (kind == "box") {
    const Eigen::Vector3d size(random.Uniform(0.03, 0.15), random.Uniform(0.03, 0.15),
                               random.Uniform(0.03, 0.15));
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
    const double r = random.Uniform(0.03, 0.045), h = random.Uniform(0.07, 0.12);
    const double sr = r / 0.04, sh = h / 0.1;
    const Eigen::Vector3d handle(0.0375 * sr, 0.016 * sr, 0.06 * sh);
    const double shift = -handle.x() / 2;
    prims.push_back(Prim("body", model::Cylinder(r, h), I, {shift, 0, h / 2}));
    prims.push_back(
        Prim("handle", model::Box(handle), I, {shift + r + handle.x() / 2, 0, 0.056 * sh}));
    o.hx = r + handle.x() / 2;
    o.hy = r;
    o.object.material = "glass";
  } else if (kind == "flask") {
    // data/models/flask.yaml (a cone body, a cylinder neck, 0.18 m tall) scaled.
    const double sr = random.Uniform(0.7, 1.0), sh = random.Uniform(0.6, 1.1);
    prims.push_back(Prim("body", model::Cone(0.051 * sr, 0.175 * sh), I, {0, 0, 0.0875 * sh}));
    prims.push_back(Prim("neck", model::Cylinder(0.018 * sr, 0.055 * sh), I, {0, 0, 0.1525 * sh}));
    o.hx = o.hy = 0.051 * sr;
    o.object.material = "glass";
  } else {
    throw std::invalid_argument("GenerateScene: unknown kind '" + kind + "'");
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

bool OnTable(const Footprint& f) {
  return std::abs(f.c.x()) + Reach(f, Eigen::Vector2d::UnitX()) <= kTableDepth / 2 - kTableMargin &&
         std::abs(f.c.y()) + Reach(f, Eigen::Vector2d::UnitY()) <= kTableWidth / 2 - kTableMargin;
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

// True when every corner of every primitive's box projects inside the image, margin included.
bool InView(const model::SceneObject& object_T, const Eigen::Isometry3d& X_CT,
            const CameraIntrinsics& K) {
  for (const auto& p : object_T.primitives) {
    const Eigen::Vector3d h = HalfBox(p.shape);
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(),
                                   (c & 4) ? h.z() : -h.z());
      const Eigen::Vector3d q = X_CT * (p.X_WP * corner);
      if (q.z() < 0.1) return false;
      const double u = K.fx * q.x() / q.z() + K.cx, v = K.fy * q.y() / q.z() + K.cy;
      if (u < kImageMargin || u > K.width - 1 - kImageMargin || v < kImageMargin ||
          v > K.height - 1 - kImageMargin) {
        return false;
      }
    }
  }
  return true;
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

// One scene drawn from `random`; false (and *why) when a placement or visibility check failed.
bool TryScene(const GeneratorOptions& options, Random& random, GeneratedScene* out,
              std::string* why) {
  // The camera.
  const Eigen::Vector3d target(random.Uniform(-kTargetJitter, kTargetJitter),
                               random.Uniform(-kTargetJitter, kTargetJitter), 0);
  const double distance = random.Uniform(options.min_distance, options.max_distance);
  const double elevation = random.Uniform(options.min_elevation, options.max_elevation);
  const double azimuth = random.Uniform(-kMaxAzimuth, kMaxAzimuth);
  const Eigen::Vector3d p_TC =
      target + distance * Eigen::Vector3d(-std::cos(elevation) * std::cos(azimuth),
                                          -std::cos(elevation) * std::sin(azimuth),
                                          std::sin(elevation));
  Eigen::Matrix3d R_TC;
  R_TC.col(2) = (target - p_TC).normalized();
  R_TC.col(0) = R_TC.col(2).cross(Eigen::Vector3d::UnitZ()).normalized();  // no roll
  R_TC.col(1) = R_TC.col(2).cross(R_TC.col(0));
  const Eigen::Isometry3d X_TC = Pose(R_TC, p_TC);
  const Eigen::Isometry3d X_CT = X_TC.inverse();

  model::Scene scene_T;
  scene_T.frame = "table";
  std::vector<Footprint> placed;
  std::vector<std::string> kinds;
  const int n = random.UniformInt(options.min_objects, options.max_objects);
  for (int i = 0; i < n; ++i) {
    const std::string kind =
        options.kinds[random.UniformInt(0, static_cast<int>(options.kinds.size()) - 1)];
    LocalObject local = MakeObject(kind, random);
    local.object.name = kind + "_" + std::to_string(i);
    bool ok = false;
    for (int k = 0; k < kPlaceTries && !ok; ++k) {
      const double x = target.x() + random.Uniform(-kRegionX, kRegionX);
      const double y = target.y() + random.Uniform(-kRegionY, kRegionY);
      const double yaw = random.Uniform(-M_PI, M_PI);
      const Footprint f = MakeFootprint(x, y, yaw, local.hx, local.hy);
      if (!OnTable(f)) continue;
      if (!std::all_of(placed.begin(), placed.end(),
                       [&](const Footprint& g) { return Separated(f, g, options.min_gap); })) {
        continue;
      }
      model::SceneObject object_T = local.object;
      PoseInto(Pose(RotZ(yaw), Eigen::Vector3d(x, y, 0)), &object_T);
      if (!InView(object_T, X_CT, options.intrinsics)) continue;
      placed.push_back(f);
      scene_T.objects.push_back(object_T);
      kinds.push_back(kind);
      ok = true;
    }
    if (!ok) {
      *why = "no free place in view for " + local.object.name;
      return false;
    }
  }

  scene_T.obstacles.push_back(BoxObstacle(
      "table", "wood", "top", Eigen::Vector3d(kTableDepth, kTableWidth, kTableThickness),
      Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -kTableThickness / 2))));
  std::vector<std::string> clutter;
  if (options.clutter) {
    // A large box (one side > 0.4 m: too large to grasp) standing at the table's back edge.
    const Eigen::Vector3d size(random.Uniform(0.12, 0.2), random.Uniform(0.42, 0.6),
                               random.Uniform(0.25, 0.4));
    for (int k = 0; k < 10; ++k) {
      const double x = kTableDepth / 2 - size.x() / 2;
      const double y = random.Uniform(-(kTableWidth - size.y()) / 2, (kTableWidth - size.y()) / 2);
      const Footprint f = MakeFootprint(x, y, 0, size.x() / 2, size.y() / 2);
      if (std::all_of(placed.begin(), placed.end(),
                      [&](const Footprint& g) { return Separated(f, g, options.min_gap); })) {
        scene_T.obstacles.push_back(
            BoxObstacle("large_box", "wood", "box", size,
                        Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, y, size.z() / 2))));
        clutter.push_back("large_box");
        placed.push_back(f);  // the flat item keeps clear of it too
        break;
      }
    }
    // A thin flat item (2-4 mm: below a 5 mm height filter above the support plane) lying on the
    // table among the objects, never under one nor in the large box.
    const Eigen::Vector3d sheet(random.Uniform(0.08, 0.2), random.Uniform(0.06, 0.15),
                                random.Uniform(0.002, 0.004));
    for (int k = 0; k < 20; ++k) {
      const double x = target.x() + random.Uniform(-kRegionX, kRegionX);
      const double y = target.y() + random.Uniform(-kRegionY, kRegionY);
      const double yaw = random.Uniform(-M_PI, M_PI);
      const Footprint f = MakeFootprint(x, y, yaw, sheet.x() / 2, sheet.y() / 2);
      if (OnTable(f) && std::all_of(placed.begin(), placed.end(), [&](const Footprint& g) {
            return Separated(f, g, options.min_gap);
          })) {
        scene_T.obstacles.push_back(
            BoxObstacle("flat_item", "plastic", "sheet", sheet,
                        Pose(RotZ(yaw), Eigen::Vector3d(x, y, sheet.z() / 2))));
        clutter.push_back("flat_item");
        break;
      }
    }
  }

  const uint64_t noise_seed = random.Next();
  OrganizedCloud cloud = RenderDepth(scene_T, X_TC, options.intrinsics, options.noise, noise_seed);
  std::vector<int> visible(scene_T.objects.size(), 0);
  for (int label : cloud.labels) {
    if (label >= 0 && label < static_cast<int>(visible.size())) ++visible[label];
  }
  for (size_t i = 0; i < visible.size(); ++i) {
    if (visible[i] < options.min_visible_pixels) {
      *why = scene_T.objects[i].name + " shows only " + std::to_string(visible[i]) + " pixels";
      return false;
    }
  }

  model::Scene truth_C = scene_T;
  truth_C.frame = "sensor";
  for (auto& o : truth_C.objects) PoseInto(X_CT, &o);
  for (auto& o : truth_C.obstacles) PoseInto(X_CT, &o);

  std::ostringstream m;
  m << scene_T.objects.size() << " object" << (scene_T.objects.size() == 1 ? "" : "s") << " (";
  for (size_t i = 0; i < visible.size(); ++i) {
    m << (i ? ", " : "") << scene_T.objects[i].name << " " << visible[i] << " px";
  }
  m << "); clutter: ";
  for (size_t i = 0; i < clutter.size(); ++i) m << (i ? ", " : "") << clutter[i];
  if (clutter.empty()) m << "none";
  m << "; camera " << Fixed(distance, 3) << " m at " << Fixed(elevation * 180 / M_PI, 1)
    << " deg elevation, " << Fixed(azimuth * 180 / M_PI, 1) << " deg azimuth; "
    << cloud.CountValid() << " of " << cloud.points.size() << " pixels with a return";

  out->truth_C = std::move(truth_C);
  out->cloud = std::move(cloud);
  out->X_TC = X_TC;
  out->kinds = std::move(kinds);
  out->visible_pixels = std::move(visible);
  out->message = m.str();
  return true;
}

}  // namespace
}  // namespace internal

const std::vector<std::string>& ObjectKinds() {
  static const std::vector<std::string> kKinds = {
      "sphere", "cylinder", "lying_cylinder", "cone", "lying_cone", "box", "mug", "flask"};
  return kKinds;
}

bool GeneratorOptions::IsValid(std::string* error) const {
  using internal::Fail;
  using internal::Num;
  const double deg = M_PI / 180;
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
  Random random(seed);
  GeneratedScene out;
  std::string why;
  for (int attempt = 1; attempt <= options.max_attempts; ++attempt) {
    if (internal::TryScene(options, random, &out, &why)) {
      out.attempts = attempt;
      out.message = "seed " + std::to_string(seed) + ": " + out.message + "; scene " +
                    std::to_string(attempt) + " drawn";
      return out;
    }
  }
  throw std::runtime_error("GenerateScene: seed " + std::to_string(seed) + ": no scene in " +
                           std::to_string(options.max_attempts) +
                           " attempts passed the placement and visibility checks; last: " + why);
}

}  // namespace sim
