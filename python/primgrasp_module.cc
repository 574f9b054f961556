// The Python module `primgrasp` (docs/python.md): the pipeline's plans of clouds and models and
// the re-execution of their grasps, as numpy arrays and plain objects. The GIL is released while
// the pipeline runs; its exceptions become ValueError (bad input) or OSError (a file that cannot
// be read), with the command line's messages.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/scene.h"
#include "perception/load_cloud.h"
#include "pipeline/cloud_options.h"
#include "pipeline/evaluate.h"
#include "pipeline/grasps_json.h"
#include "pipeline/plan_cloud.h"
#include "pipeline/plan_options.h"
#include "pipeline/plan_scene.h"
#include "planning/planner.h"

namespace py = pybind11;

namespace {

namespace fs = std::filesystem;

using Matrix4 = Eigen::Matrix4d;
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// A bad input file: OSError when `path` cannot be opened, else ValueError, with `message`.
[[noreturn]] void ThrowFor(const std::string& message, const std::vector<std::string>& paths) {
  for (const std::string& path : paths) {
    std::ifstream in(path);
    if (!in) {
      PyErr_SetObject(PyExc_OSError, py::make_tuple(ENOENT, message).ptr());
      throw py::error_already_set();
    }
  }
  throw py::value_error(message);
}

// Runs `f` without the GIL, and raises its exceptions as ValueError or OSError (ThrowFor).
template <typename F>
auto Run(const std::vector<std::string>& paths, F f) -> decltype(f()) {
  std::optional<std::string> message;
  {
    py::gil_scoped_release release;
    try {
      return f();
    } catch (const std::exception& e) {
      message = e.what();
    }
  }
  ThrowFor(*message, paths);
}

struct Primitive {
  std::string name, type;
  Matrix4 pose;
  std::vector<double> sizes;  // sphere: radius; cylinder, cone: radius, height; box: x, y, z.
};

struct Grasp {
  int rank = 0;
  Matrix4 pose, start_pose;
  double epsilon = 0, volume = 0;
  bool force_closure = false;
  std::optional<double> lift;        // per newton of grip along the up; none without an up
  std::optional<bool> holds_weight;  // none when the weight, the grip or the up is not known
  Eigen::VectorXd dofs;
  std::string preshape, rule, primitive;
  Points contact_positions, contact_normals;
};

struct Object {
  std::string name;
  bool graspable = true;
  std::string reason;          // why not, when not graspable
  double weight = 0;           // N, at the plan's object density
  std::optional<double> grip;  // N: a parallel jaw's; none for revolute fingers
  std::optional<Eigen::Vector3d> up;
  std::vector<Primitive> primitives;
  std::vector<Grasp> grasps;  // best first
};

// What to_json and evaluate need of a plan.
struct PlanRecord {
  model::Scene scene;
  std::string source;
  unsigned seed = 0;
  std::vector<planning::ObjectPlan> plans;
  hand::HandModel hand;
  std::string hand_material;
};

struct Result {
  std::string source, frame;
  std::vector<Object> objects;
  std::shared_ptr<const PlanRecord> record;

  std::string ToJson(bool reproducible) const {
    return pipeline::GraspsJsonText(record->scene, record->source, record->seed, reproducible,
                                    record->plans, record->hand);
  }
};

Primitive ToPrimitive(const model::Primitive& p) {
  Primitive out;
  out.name = p.name;
  out.type = model::TypeName(p.shape);
  out.pose = p.X_WP.matrix();
  if (const auto* s = std::get_if<model::Sphere>(&p.shape)) out.sizes = {s->radius()};
  if (const auto* c = std::get_if<model::Cylinder>(&p.shape))
    out.sizes = {c->radius(), c->height()};
  if (const auto* c = std::get_if<model::Cone>(&p.shape)) out.sizes = {c->radius(), c->height()};
  if (const auto* b = std::get_if<model::Box>(&p.shape)) {
    out.sizes = {b->size().x(), b->size().y(), b->size().z()};
  }
  return out;
}

Grasp ToGrasp(const planning::ObjectPlan& plan, const planning::GraspResult& g, int rank) {
  Grasp out;
  out.rank = rank;
  if (plan.up_W) out.lift = g.quality.lift;
  if (planning::WeightKnown(plan)) out.holds_weight = planning::HoldsWeight(plan, g.quality);
  out.pose = g.X_WH.matrix();
  out.start_pose = g.candidate.X_WH_start.matrix();
  out.epsilon = g.quality.epsilon;
  out.volume = g.quality.volume;
  out.force_closure = g.quality.force_closure;
  out.dofs = g.dofs;
  out.preshape = g.candidate.preshape;
  out.rule = g.candidate.rule;
  out.primitive = g.candidate.primitive;
  out.contact_positions.resize(static_cast<int>(g.contacts.size()), 3);
  out.contact_normals.resize(static_cast<int>(g.contacts.size()), 3);
  for (size_t k = 0; k < g.contacts.size(); ++k) {
    out.contact_positions.row(static_cast<int>(k)) = g.contacts[k].contact.p_W.transpose();
    out.contact_normals.row(static_cast<int>(k)) = g.contacts[k].contact.nhat_W.transpose();
  }
  return out;
}

Result MakeResult(PlanRecord record, const std::vector<int>& targets) {
  Result r;
  r.source = record.source;
  r.frame = record.scene.frame;
  for (size_t i = 0; i < record.plans.size(); ++i) {
    const planning::ObjectPlan& plan = record.plans[i];
    Object o;
    o.name = plan.object;
    o.graspable = plan.graspable;
    o.reason = plan.reason;
    o.weight = plan.weight;
    if (std::isfinite(plan.grip)) o.grip = plan.grip;
    o.up = plan.up_W;
    for (const auto& p : record.scene.objects[targets[i]].primitives) {
      o.primitives.push_back(ToPrimitive(p));
    }
    for (size_t k = 0; k < plan.ranked.size(); ++k) {
      o.grasps.push_back(ToGrasp(plan, plan.ranked[k], static_cast<int>(k) + 1));
    }
    r.objects.push_back(std::move(o));
  }
  r.record = std::make_shared<const PlanRecord>(std::move(record));
  return r;
}

struct PlanArgs {
  pipeline::PlanOptions plan;
  std::string hand_dir, hand_material;
};

PlanArgs MakePlanArgs(const std::string& object, const std::string& density, int threads,
                      unsigned seed, bool volume, bool support, const std::string& hand_dir,
                      const std::string& hand_material, double object_density) {
  if (threads < 0) throw py::value_error("threads: expected a whole number >= 0");
  if (!(object_density >= 0) || !std::isfinite(object_density)) {
    throw py::value_error("object_density: expected a finite number >= 0 (kg/m^3); got " +
                          std::to_string(object_density));
  }
  PlanArgs a;
  a.plan.object = object;
  a.plan.density = density;
  a.plan.threads = threads;
  a.plan.seed = seed;
  a.plan.volume = volume;
  a.plan.support = support;
  a.hand_dir = hand_dir;
  a.hand_material = hand_material;
  a.plan.object_density = object_density;
  return a;
}

perception::PointCloud ToCloud(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 2 || a.shape(1) != 3) {
    throw py::value_error("points: expected an (N, 3) array of x, y, z in metres");
  }
  perception::PointCloud cloud;
  const auto v = a.unchecked<2>();
  cloud.points.reserve(static_cast<size_t>(v.shape(0)));
  for (py::ssize_t i = 0; i < v.shape(0); ++i) {
    const Eigen::Vector3d p(v(i, 0), v(i, 1), v(i, 2));
    if (p.allFinite()) cloud.points.push_back(p.cast<float>());
  }
  return cloud;
}

std::optional<Eigen::Isometry3d> ToPose(const std::optional<Matrix4>& m) {
  if (!m) return std::nullopt;
  Eigen::Isometry3d X;
  X.matrix() = *m;
  if (!m->allFinite() || (m->row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9 ||
      !(X.linear().transpose() * X.linear()).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
      X.linear().determinant() < 0) {
    throw py::value_error("sensor_pose: expected a finite 4x4 rigid transform");
  }
  return X;
}

py::array_t<double> LoadCloudArray(const std::string& path, const std::string& units) {
  perception::LoadOptions options;
  options.units = units;
  const perception::LoadResult load =
      Run({path}, [&] { return perception::LoadCloud(path, options); });
  py::array_t<double> out({static_cast<py::ssize_t>(load.cloud.size()), py::ssize_t{3}});
  auto v = out.mutable_unchecked<2>();
  for (size_t i = 0; i < load.cloud.size(); ++i) {
    for (int d = 0; d < 3; ++d) v(static_cast<py::ssize_t>(i), d) = load.cloud.points[i][d];
  }
  return out;
}

Result PlanCloudPy(const py::object& cloud, const std::optional<Matrix4>& sensor_pose,
                   const PlanArgs& a, const pipeline::CloudPlanOptions& cs) {
  const bool is_path = py::isinstance<py::str>(cloud) || py::hasattr(cloud, "__fspath__");
  std::string path;
  perception::PointCloud points;
  if (is_path) {
    path = py::str(py::module_::import("os").attr("fspath")(cloud)).cast<std::string>();
    if (sensor_pose) throw py::value_error("sensor_pose: only with points, not with a cloud file");
  } else {
    points = ToCloud(cloud.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>());
  }
  const std::optional<Eigen::Isometry3d> X_WC = ToPose(sensor_pose);
  std::vector<std::string> paths;
  if (is_path) paths.push_back(path);
  return Run(paths, [&] {
    const hand::HandModel hand = pipeline::LoadHand(a.hand_dir, a.hand_material);
    pipeline::CloudPlan plan = is_path ? pipeline::PlanCloud(path, hand, a.plan, cs)
                                       : pipeline::PlanCloud(points, hand, a.plan, cs, X_WC);
    PlanRecord record{std::move(plan.fit.scene),
                      is_path ? path : "points",
                      a.plan.seed,
                      std::move(plan.plans),
                      hand,
                      a.hand_material};
    return MakeResult(std::move(record), plan.targets);
  });
}

Result PlanModelPy(const std::string& path, const PlanArgs& a) {
  return Run({path}, [&] {
    const hand::HandModel hand = pipeline::LoadHand(a.hand_dir, a.hand_material);
    model::Scene scene = model::LoadScene(path);
    pipeline::ScenePlan plan = pipeline::PlanScene(scene, path, hand, a.plan);
    PlanRecord record{std::move(scene),      path, a.plan.seed,
                      std::move(plan.plans), hand, a.hand_material};
    return MakeResult(std::move(record), plan.targets);
  });
}

struct Verdict {
  std::string object;
  int rank = 0;
  std::optional<std::string> closed_on;
  std::string outcome;
  bool force_closure = false;
  double epsilon = 0;
  int contacts = 0;
};

// A file in the temporary folder, removed when it goes out of scope.
class TempFile {
 public:
  explicit TempFile(const std::string& text) {
    std::string name = (fs::temp_directory_path() / "primgrasp-grasps-XXXXXX").string();
    const int fd = mkstemp(name.data());
    if (fd < 0) throw std::runtime_error(name + ": cannot create a temporary file");
    close(fd);
    path_ = name;
    std::ofstream(path_) << text;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::vector<Verdict> EvaluatePy(const py::object& grasps, const std::string& truth, int threads) {
  if (threads < 0) throw py::value_error("threads: expected a whole number >= 0");
  pipeline::EvaluateOptions options;
  options.threads = threads;
  std::optional<std::string> text;
  std::string grasps_path;
  if (py::isinstance<Result>(grasps)) {
    const Result& r = grasps.cast<const Result&>();
    text = r.ToJson(true);
    options.hand_dir = r.record->hand.dir();
    options.hand_material = r.record->hand_material;
  } else {
    grasps_path = py::str(py::module_::import("os").attr("fspath")(grasps)).cast<std::string>();
  }
  std::vector<std::string> paths{truth};
  if (!text) paths.push_back(grasps_path);
  return Run(paths, [&] {
    std::optional<TempFile> file;
    if (text) file.emplace(*text);
    const pipeline::GraspsEvaluation e =
        pipeline::EvaluateGraspsFile(text ? file->path() : grasps_path, truth, options);
    std::vector<Verdict> out;
    size_t v = 0;
    for (const auto& object : e.file.objects) {
      for (const auto& g : object.grasps) {
        const pipeline::Verdict& d = e.verdicts[v++];
        out.push_back(
            {object.name, g.rank, d.closed_on, d.outcome, d.force_closure, d.epsilon, d.contacts});
      }
    }
    return out;
  });
}

}  // namespace

PYBIND11_MODULE(primgrasp, m) {
  m.doc() = "primgrasp: grasps of point clouds and primitive models for the Barrett hand";
  m.attr("__version__") = PRIMGRASP_VERSION;

  py::class_<Primitive>(m, "Primitive")
      .def_readonly("name", &Primitive::name)
      .def_readonly("type", &Primitive::type, "sphere, cylinder, cone or box")
      .def_readonly("pose", &Primitive::pose, "4x4: the primitive's frame (centre, axis +z)")
      .def_readonly("sizes", &Primitive::sizes,
                    "m: sphere [radius]; cylinder, cone [radius, height]; box [x, y, z]")
      .def("__repr__",
           [](const Primitive& p) { return "<Primitive " + p.name + ": " + p.type + ">"; });

  py::class_<Grasp>(m, "Grasp")
      .def_readonly("rank", &Grasp::rank, "1 is the best")
      .def_readonly("pose", &Grasp::pose, "4x4: the palm at the final grasp")
      .def_readonly("start_pose", &Grasp::start_pose, "4x4: the palm where the approach starts")
      .def_readonly("epsilon", &Grasp::epsilon)
      .def_readonly("volume", &Grasp::volume)
      .def_readonly("force_closure", &Grasp::force_closure)
      .def_readonly("lift", &Grasp::lift,
                    "the most weight the grip holds, per newton of grip, along the object's up "
                    "(None without a support)")
      .def_readonly("holds_weight", &Grasp::holds_weight,
                    "force closure and lift x grip >= planning::kWeightMargin (1.5) x weight "
                    "(None when the grip, the weight or the up is not known: the Barrett hand's "
                    "grip is not)")
      .def_readonly("dofs", &Grasp::dofs, "the hand's DOF values at the final grasp (rad)")
      .def_readonly("preshape", &Grasp::preshape)
      .def_readonly("rule", &Grasp::rule)
      .def_readonly("primitive", &Grasp::primitive, "the primitive the grasp was generated from")
      .def_property_readonly(
          "contacts",
          [](const Grasp& g) { return py::make_tuple(g.contact_positions, g.contact_normals); },
          "(positions (K, 3), normals (K, 3) into the object)")
      .def("__repr__", [](const Grasp& g) {
        return "<Grasp " + std::to_string(g.rank) + ": " + g.rule + " on " + g.primitive +
               ", epsilon " + std::to_string(g.epsilon) + ">";
      });

  py::class_<Object>(m, "Object")
      .def_readonly("name", &Object::name)
      .def_readonly("graspable", &Object::graspable,
                    "False when the hand cannot hold it with these materials (then no grasps)")
      .def_readonly("reason", &Object::reason, "why it is not graspable ('' when it is)")
      .def_readonly("weight", &Object::weight,
                    "N: the weight of its primitives' volume at object_density")
      .def_readonly("grip", &Object::grip, "N: a parallel jaw's grip; None when not known")
      .def_readonly("up", &Object::up, "the support's normal the lift is measured along, or None")
      .def_readonly("primitives", &Object::primitives)
      .def_readonly("grasps", &Object::grasps, "best first")
      .def("__repr__", [](const Object& o) {
        return "<Object " + o.name + ": " + std::to_string(o.grasps.size()) + " grasps>";
      });

  py::class_<Result>(m, "Result")
      .def_readonly("source", &Result::source)
      .def_readonly("frame", &Result::frame, "the frame every pose is in")
      .def_readonly("objects", &Result::objects)
      .def("to_json", &Result::ToJson, py::arg("reproducible") = false,
           "The grasps.json text `primgrasp plan` writes (reproducible: timings as 0, as with "
           "--reproducible)");

  py::class_<Verdict>(m, "Verdict")
      .def_readonly("object", &Verdict::object)
      .def_readonly("rank", &Verdict::rank)
      .def_readonly("closed_on", &Verdict::closed_on, "the object the hand closed on, or None")
      .def_readonly("outcome", &Verdict::outcome)
      .def_readonly("force_closure", &Verdict::force_closure)
      .def_readonly("epsilon", &Verdict::epsilon)
      .def_readonly("contacts", &Verdict::contacts)
      .def("__repr__", [](const Verdict& v) {
        return "<Verdict " + v.object + " " + std::to_string(v.rank) + ": " + v.outcome + ">";
      });

  m.def("bundled_hand_dir", &hand::BundledHandDir, py::arg("name") = "barrett",
        "The folder of a bundled hand, 'barrett' (default), 'franka' or 'robotiq_2f85' (an "
        "install's share/primgrasp, else the source tree's data; $PRIMGRASP_DATA_DIR first when "
        "set)");

  m.def("load_cloud", &LoadCloudArray, py::arg("path"), py::arg("units") = "auto",
        "The finite points of a PCD or PLY file as an (N, 3) float64 array in metres");

  m.def(
      "plan_cloud",
      [](const py::object& cloud, const std::optional<Matrix4>& sensor_pose, int threads,
         unsigned seed, const std::string& object, const std::string& density, bool volume,
         bool support, const std::string& hand, const std::string& hand_material,
         const std::string& units, double max_range, double voxel_size,
         const std::vector<double>& up, double octree_resolution, const std::string& unknown,
         const std::string& object_mesh, const std::string& ranking,
         const std::string& ranking_without, double object_density) {
        const PlanArgs a = MakePlanArgs(object, density, threads, seed, volume, support, hand,
                                        hand_material, object_density);
        pipeline::CloudPlanOptions cs;
        cs.cloud.units = units;
        cs.cloud.max_range = max_range;
        cs.cloud.voxel_size = voxel_size;
        cs.cloud.up = up;
        cs.octree_resolution = octree_resolution;
        cs.unknown = unknown;
        cs.object_mesh = object_mesh;
        cs.ranking = ranking;
        cs.ranking_without = ranking_without;
        return PlanCloudPy(cloud, sensor_pose, a, cs);
      },
      py::arg("cloud"), py::arg("sensor_pose") = py::none(), py::arg("threads") = 0,
      py::arg("seed") = 0u, py::arg("object") = "all", py::arg("density") = "default",
      py::arg("volume") = true, py::arg("support") = true, py::arg("hand") = "",
      py::arg("hand_material") = "", py::arg("units") = "auto", py::arg("max_range") = 2.0,
      py::arg("voxel_size") = 0.003, py::arg("up") = std::vector<double>{},
      py::arg("octree_resolution") = 0.005, py::arg("unknown") = "occupied",
      py::arg("object_mesh") = "reconstructed", py::arg("ranking") = "robust",
      py::arg("ranking_without") = "", py::arg("object_density") = 500.0,
      "Fits a cloud (a PCD/PLY path, or an (N, 3) array of points in metres) and plans its "
      "objects, as `primgrasp plan CLOUD` does. sensor_pose (4x4, points only): the sensor's "
      "pose in the cloud's frame.");

  m.def(
      "plan_model",
      [](const std::string& path, int threads, unsigned seed, const std::string& object,
         const std::string& density, bool volume, bool support, const std::string& hand,
         const std::string& hand_material, double object_density) {
        return PlanModelPy(path, MakePlanArgs(object, density, threads, seed, volume, support, hand,
                                              hand_material, object_density));
      },
      py::arg("path"), py::arg("threads") = 0, py::arg("seed") = 0u, py::arg("object") = "all",
      py::arg("density") = "default", py::arg("volume") = true, py::arg("support") = true,
      py::arg("hand") = "", py::arg("hand_material") = "", py::arg("object_density") = 500.0,
      "Plans the objects of a primitive model or world (YAML), as `primgrasp plan MODEL` does.");

  m.def("evaluate", &EvaluatePy, py::arg("grasps"), py::arg("truth"), py::arg("threads") = 0,
        "Re-executes every grasp of a Result (or a grasps.json path) in the scene `truth` (YAML), "
        "as `primgrasp evaluate` does: one Verdict per grasp, in order.");
}
