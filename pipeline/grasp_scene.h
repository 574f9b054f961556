#pragma once
/// @file
/// A scene entry's geometry and the grasp scene of one target: what a grasp must touch and what it
/// must not pass through; the table the objects stand on.

#include <map>
#include <optional>
#include <string>

#include "model/mesh.h"
#include "model/scene.h"
#include "planning/planner.h"

namespace pipeline {

/// Meshes by file path (SceneObject::mesh_path), so that a mesh in memory is not read again:
/// a plan of a cloud puts the meshes it names in it.
using MeshCache = std::map<std::string, model::TriangleMesh>;

/// The geometry grasps are tested on: the object's true mesh if it has one (from `cache` when it
/// holds its path, else read from the file), else its primitives.
model::TriangleMesh ObjectMesh(const model::SceneObject& object, const MeshCache* cache = nullptr);

/// What a grasp of `target` must touch (its mesh, material, centre of mass and torque scale) and
/// must not pass through (every other object and obstacle of `scene`). Meshes come from `cache`
/// where it holds them (ObjectMesh).
planning::GraspScene MakeGraspScene(const model::Scene& scene, const model::SceneObject& target,
                                    const MeshCache* cache = nullptr);

/// The table the objects of `scene` stand on: the top face of its obstacle named "table" when that
/// is one box (the face of the box's thinnest axis that faces the objects' centres); none
/// otherwise.
std::optional<planning::SupportPlane> SupportOf(const model::Scene& scene);

/// `table` raised `height` (m) along its normal, through the point there over or under `p_W`.
planning::SupportPlane RaisedSupport(const planning::SupportPlane& table, double height,
                                     const Eigen::Vector3d& p_W);

/// The plane `object` (one of scene's objects) stands on: SupportOf(scene), raised along its
/// normal to the highest point of the object or obstacle `object.rests_on` names (a can on a box:
/// the box's top face), through the point under the object's centre of mass. SupportOf(scene)
/// when rests_on is empty or names nothing of the scene; none without a table.
std::optional<planning::SupportPlane> SupportOf(const model::Scene& scene,
                                                const model::SceneObject& object);

}  // namespace pipeline
