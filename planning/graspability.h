#pragma once
/// @file
/// Whether a hand can hold an object at all, from physics alone: the object's primitives, the
/// friction of the materials and the plane it rests on. The planner reports an object that fails
/// these rules as not graspable instead of ranking grasps that cannot hold it.
///
/// A primitive cannot be held when
/// - `span`: its narrowest width exceeds the hand's span (HandSpan). On a support the widths are
///   taken across the support's normal (the fingers cannot reach under the object), at 1° steps
///   of direction; without one, along the primitive's own axes and across its symmetry axis.
///   A cone whose half-angle is within the friction cone, atan(mu), is exempt: a pinch across its
///   side holds at any section, and its sections narrow to the apex.
/// - `cone`: it is a cone standing on its base on the support (axis within 20° of the normal, apex
///   up, base within 1 cm of the plane) whose half-angle exceeds the friction cone, atan(mu): every
///   force a contact on its side can apply points down, into the table, and its base is on the
///   table, so nothing lifts it. (Contacts that would need friction mu or more to push up.)
/// An object cannot be held when none of its primitives can (holding one part holds the object);
/// its reason names each part's. Deterministic; ties (a width or angle equal to the limit) count
/// as graspable.

#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "model/primitive.h"
#include "planning/grasp_generation.h"

namespace planning {

struct Graspability {
  bool graspable = true;
  /// Why not, e.g. "narrowest width 0.320 m exceeds the hand's span 0.317 m"; empty when graspable.
  std::string reason;
};

/// The hand's span, m: over its preshapes, the largest distance between two fingertip points
/// (`p_LT`) along the palm's x axis (toward the thumb, the direction a wrap closes in): the widest
/// pair of parallel faces its fingertips can oppose (Barrett: the open cylindrical preshape, thumb
/// against fingers, 0.317 m; on the true shapes a 30 cm cube holds and a 32 cm one does not). 0
/// for a hand with fewer than two fingers.
double HandSpan(const hand::HandModel& hand);

/// The force a parallel jaw's fingers press an object with together, N: the sum of its fingers'
/// URDF efforts (Franka: 2 × 20 N), the force `simulate` drives each with. Infinity for a hand
/// with revolute fingers (a contact's force depends on where along the finger it lies) or a
/// finger whose effort is 0 (not given): the grip is then not known.
double JawGrip(const hand::HandModel& hand);

/// The most friction the hand's contact links have with `object_material` (the friction table,
/// friction.h). Throws std::invalid_argument for an unknown material.
double MostFriction(const hand::HandModel& hand, const std::string& object_material);

/// The rules above for an object of `primitives` (at least one) with friction `mu` (>= 0) and hand
/// span `span` (m, > 0). Throws std::invalid_argument for no primitives or a bad mu or span.
Graspability AssessGraspability(const std::vector<model::Primitive>& primitives, double span,
                                double mu, const std::optional<SupportPlane>& support);

}  // namespace planning
