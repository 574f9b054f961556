#include "physics/physics_options.h"

#include <cmath>
#include <sstream>

namespace physics {

bool PhysicsOptions::IsValid(std::string* error) const {
  auto bad = [&](const std::string& field, double value, const std::string& want) {
    std::ostringstream s;
    s << field << ": must be " << want << "; got " << value;
    if (error) *error = s.str();
    return false;
  };
  const std::pair<const char*, double> positive[] = {{"timestep", timestep},
                                                     {"impratio", impratio},
                                                     {"density", density},
                                                     {"palm_kp", palm_kp},
                                                     {"finger_kp", finger_kp},
                                                     {"finger_armature", finger_armature},
                                                     {"proximal_torque", proximal_torque},
                                                     {"distal_torque", distal_torque},
                                                     {"spread_torque", spread_torque},
                                                     {"jaw_kp", jaw_kp},
                                                     {"jaw_armature", jaw_armature},
                                                     {"approach_speed", approach_speed},
                                                     {"max_travel", max_travel},
                                                     {"close_time", close_time},
                                                     {"lift_time", lift_time},
                                                     {"shake_frequency", shake_frequency},
                                                     {"held_distance", held_distance},
                                                     {"held_angle_deg", held_angle_deg}};
  for (const auto& [field, v] : positive) {
    if (!std::isfinite(v) || v <= 0) return bad(field, v, "finite and > 0");
  }
  const std::pair<const char*, double> non_negative[] = {{"torsion", torsion},
                                                         {"palm_kv", palm_kv},
                                                         {"finger_kv", finger_kv},
                                                         {"settle_time", settle_time},
                                                         {"squeeze_time", squeeze_time},
                                                         {"lift_height", lift_height},
                                                         {"hold_time", hold_time},
                                                         {"shake_amplitude", shake_amplitude},
                                                         {"gear_hold_torque", gear_hold_torque},
                                                         {"gear_hold_kp", gear_hold_kp},
                                                         {"gear_hold_kv", gear_hold_kv},
                                                         {"jaw_force", jaw_force},
                                                         {"jaw_kv", jaw_kv}};
  for (const auto& [field, v] : non_negative) {
    if (!std::isfinite(v) || v < 0) return bad(field, v, "finite and >= 0");
  }
  if (iterations < 1) return bad("iterations", iterations, ">= 1");
  if (noslip_iterations < 0) return bad("noslip_iterations", noslip_iterations, ">= 0");
  if (shake_cycles < 0) return bad("shake_cycles", shake_cycles, ">= 0");
  if (hand_box_split < 1 || hand_box_split > 8)
    return bad("hand_box_split", hand_box_split, "in [1, 8]");
  return true;
}

}  // namespace physics
