#pragma once
/// @file
/// One grasp of a scene as a MuJoCo model in MJCF (MuJoCo 2.2's XML): every object a free body of
/// its primitives (spheres, cylinders and boxes as MuJoCo's own geoms, a cone as a mesh of which
/// MuJoCo takes the convex hull) at PhysicsOptions::density; the obstacles static (a table plane
/// added under the objects when the scene has no obstacle); the hand's links from the URDF's
/// collision primitives, carried by three slide joints along the gravity frame's axes at the
/// grasp's start pose, its joints position-servoed within their limits. Every contact pair is
/// listed with the friction of planning::FrictionCoefficient for its two materials.
///
/// Frames: the MJCF world is the scene frame W; gravity points along -z of the gravity frame G:
/// -z_W for the frame "world", else along the normal of the obstacle called "table" away from
/// the objects.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "model/scene.h"
#include "physics/physics_options.h"

namespace physics {

/// Names the simulation looks up in the model, and what the XML cannot say.
struct MjcfScene {
  std::string xml;                        ///< The whole model, with a keyframe "start".
  std::vector<std::string> object_names;  ///< Scene objects, in order; body "object/<name>".
  Eigen::Matrix3d R_WG = Eigen::Matrix3d::Identity();     ///< The gravity frame's axes in W.
  Eigen::Vector3d approach_G = Eigen::Vector3d::UnitZ();  ///< z_H at the start, in G.
  /// Per hand joint actuator (the model's actuators after the slides "hand/x", "hand/y",
  /// "hand/z"): its target at the preshape and when closed (rad). A flexion DOF closes to its upper
  /// limit; with breakaway a distal joint has its own actuator, closing to its coupling's value
  /// there; the spread holds the preshape.
  std::vector<double> actuator_start, actuator_closed;
  /// Per actuator, its target at the planned grasp (BuildMjcf's `planned` DOFs, between the start
  /// and the closed target); the closed target when no plan is given.
  std::vector<double> actuator_contact;
  /// Per actuator, whether it drives a closing finger hinge through a gear that does not
  /// back-drive (held against opening by PhysicsOptions::gear_hold_*); not the spread, not a jaw.
  std::vector<bool> actuator_gear;
};

/// The model of `scene` with `hand` at palm pose X_WH_start and DOF values `preshape` (the hand's
/// DOF order); `planned`, when given, the DOF values of the planned grasp, which the fingers close
/// to together before they squeeze. Throws std::invalid_argument naming the field when the scene
/// has no object, its frame has no known gravity direction, a material is unknown, or the preshape
/// or the plan has the wrong size.
MjcfScene BuildMjcf(const model::Scene& scene, const hand::HandModel& hand,
                    const Eigen::Isometry3d& X_WH_start, const Eigen::VectorXd& preshape,
                    const PhysicsOptions& options,
                    const std::optional<Eigen::VectorXd>& planned = std::nullopt);

}  // namespace physics
