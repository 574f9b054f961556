#include "pipeline/grasp_scene.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <stdexcept>

#include "arm/arm_model.h"
#include "planning/arm_reach.h"

namespace pipeline {

// The geometry grasps are tested on: the object's true mesh if it has one, else its primitives.
model::TriangleMesh ObjectMesh(const model::SceneObject& object, const MeshCache* cache) {
  if (object.mesh_path.empty()) return model::PrimitivesMesh(object);
  if (cache != nullptr) {
    const auto it = cache->find(object.mesh_path);
    if (it != cache->end()) return it->second;
  }
  return model::ReadPly(object.mesh_path);
}

planning::GraspScene MakeGraspScene(const model::Scene& scene, const model::SceneObject& target,
                                    const MeshCache* cache) {
  planning::GraspScene gs;
  gs.object_W = ObjectMesh(target, cache);
  if (gs.object_W.empty()) {
    throw std::runtime_error(scene.source_path + ": object '" + target.name + "' has no geometry");
  }
  gs.object_material = target.material;
  gs.center_W = model::CenterOfMass(target);
  gs.torque_scale = 0;
  for (const auto& v : gs.object_W.vertices) {
    gs.torque_scale = std::max(gs.torque_scale, (v - gs.center_W).norm());
  }
  for (const auto& o : scene.objects) {
    if (o.name != target.name) gs.obstacles_W.push_back(ObjectMesh(o, cache));
  }
  for (const auto& o : scene.obstacles) gs.obstacles_W.push_back(ObjectMesh(o, cache));
  if (scene.arm) {
    arm::ArmModel puma = [&] {
      try {
        return arm::ArmModel::Load(arm::BundledArmDir(scene.arm->model));
      } catch (const std::exception& e) {
        throw std::runtime_error(scene.source_path + ": arm.model: " + e.what());
      }
    }();
    // The arm's links must miss every object (the target too) and obstacle: their primitives
    // as solids, and the meshes of entries that have no primitives.
    std::vector<model::Primitive> solids;
    std::vector<model::TriangleMesh> meshes;
    for (const auto* list : {&scene.objects, &scene.obstacles}) {
      for (const auto& e : *list) {
        solids.insert(solids.end(), e.primitives.begin(), e.primitives.end());
        if (e.primitives.empty()) meshes.push_back(ObjectMesh(e, cache));
      }
    }
    gs.arm = std::make_shared<planning::ArmReachChecker>(std::make_shared<planning::ArmReach>(
        std::move(puma), scene.arm->X_WB, scene.arm->X_FH, meshes, solids));
  }
  return gs;
}

std::optional<planning::SupportPlane> SupportOf(const model::Scene& scene) {
  for (const auto& o : scene.obstacles) {
    if (o.name != "table" || o.primitives.size() != 1) continue;
    const auto* box = std::get_if<model::Box>(&o.primitives[0].shape);
    if (!box) continue;
    const Eigen::Isometry3d& X_WT = o.primitives[0].X_WP;
    int k = 0;
    box->size().minCoeff(&k);
    Eigen::Vector3d n = X_WT.linear().col(k);
    // Up is toward the objects (their centres of mass on average).
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& object : scene.objects) centre += model::CenterOfMass(object);
    if (!scene.objects.empty()) centre /= static_cast<double>(scene.objects.size());
    if ((centre - X_WT.translation()).dot(n) < 0) n = -n;
    planning::SupportPlane s;
    s.nhat_W = n.normalized();
    s.p_W = X_WT.translation() + box->size()[k] / 2 * s.nhat_W;
    return s;
  }
  return std::nullopt;
}

planning::SupportPlane RaisedSupport(const planning::SupportPlane& table, double height,
                                     const Eigen::Vector3d& p_W) {
  planning::SupportPlane s = table;
  s.p_W = p_W - (s.nhat_W.dot(p_W - table.p_W) - height) * s.nhat_W;
  return s;
}

std::optional<planning::SupportPlane> SupportOf(const model::Scene& scene,
                                                const model::SceneObject& object) {
  const std::optional<planning::SupportPlane> s = SupportOf(scene);
  if (!s || object.rests_on.empty()) return s;
  const model::SceneObject* under = model::FindObject(scene, object.rests_on);
  for (const auto& o : scene.obstacles)
    if (!under && o.name == object.rests_on) under = &o;
  if (!under || under->primitives.empty()) return s;
  double top = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : model::PrimitivesMesh(*under).vertices)
    top = std::max(top, s->nhat_W.dot(v - s->p_W));
  return RaisedSupport(*s, top, model::CenterOfMass(object));
}

}  // namespace pipeline
