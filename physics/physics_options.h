#pragma once
/// @file
/// Every parameter of the physics check (docs/physics.md gives each one's reason): MuJoCo's
/// timestep, solver and contact settings, the object's density, the hand's drives and grip
/// torques, and the motion (approach, close, lift, shake). SI units: m, s, kg, N, N·m, rad.

#include <string>

namespace physics {

struct PhysicsOptions {
  // MuJoCo.
  double timestep = 0.001;  ///< s; the semi-implicit Euler step.
  double impratio = 10;     ///< Frictional to normal impedance ratio (elliptic cones): less creep.
  int iterations = 100;     ///< Newton solver iterations per step.
  /// MuJoCo's noslip post-solver iterations: they remove the creep of soft frictional contacts.
  int noslip_iterations = 10;
  double torsion = 0.005;  ///< m: torsional friction = torsion * mu (condim 4), a 5 mm patch.
  /// Each hand box is cut into this many boxes along each of its two longest sides, so that a
  /// face touches a curved object at up to hand_box_split^2 points (MuJoCo 2.2 collides a box
  /// with a cylinder, a mesh or a sphere at one point); 1: the URDF's boxes as they are.
  int hand_box_split = 3;
  // The object.
  double density = 500;  ///< kg/m^3 of the object's primitives (household objects are hollow).
  // The hand.
  double palm_kp = 2e4;           ///< N/m: the palm's position servo along each world axis.
  double palm_kv = 400;           ///< N·s/m: its damping.
  double finger_kp = 20;          ///< N·m/rad: each finger joint's position servo.
  double finger_kv = 1;           ///< N·m·s/rad.
  double finger_armature = 0.01;  ///< kg·m^2: the geared motor's inertia at each hand joint.
  double proximal_torque = 1.0;   ///< N·m: the most a flexion motor applies (the grip).
  double distal_torque = 0.5;     ///< N·m: the most a distal joint applies (breakaway drive).
  double spread_torque = 2.0;     ///< N·m: the spread motor's limit (it holds the preshape).
  /// N·m: the most a closing joint's gear resists being opened from the furthest it has closed
  /// (the Barrett hand's fingers are driven through worm gears, which do not back-drive); 0: the
  /// joints are back-driven as soon as a load exceeds the motor's torque.
  double gear_hold_torque = 10.0;
  double gear_hold_kp = 200;  ///< N·m/rad: the stiffness of that hold.
  double gear_hold_kv = 2;    ///< N·m·s/rad: its damping.
  /// N: the most a parallel jaw's finger pushes (each finger); 0: its joint's URDF effort limit.
  double jaw_force = 0;
  double jaw_kp = 1e4;        ///< N/m: each jaw finger's position servo.
  double jaw_kv = 100;        ///< N·s/m: its damping.
  double jaw_armature = 0.5;  ///< kg: the jaw drive's reflected inertia at each finger.
  // The motion.
  double settle_time = 0.1;       ///< s the object rests on the table before the hand moves.
  double approach_speed = 0.1;    ///< m/s along the approach (+z_H) until the hand touches.
  double max_travel = 0.4;        ///< m: the approach gives up after this far (the planner's).
  double close_time = 1.0;        ///< s: flexion targets ramp from the preshape to the upper limit.
  double squeeze_time = 0.3;      ///< s the closed hand waits for the grip to build.
  double lift_height = 0.1;       ///< m, against gravity.
  double lift_time = 1.0;         ///< s, a cosine (smooth) profile.
  double hold_time = 0.3;         ///< s after the lift and after the shake.
  double shake_amplitude = 0.04;  ///< m: each axis's swing, 0 -> amplitude -> 0 per cycle.
  double shake_frequency = 2;     ///< Hz: peak acceleration amplitude/2 * (2 pi f)^2 = 3.16 m/s^2.
  int shake_cycles = 2;           ///< per axis; the axes x, y, z of the gravity frame in turn.
  // The verdict.
  double held_distance = 0.02;  ///< m the object may move relative to the palm.
  double held_angle_deg = 10;   ///< degrees it may turn relative to the palm.

  /// True when every value is finite and in range; otherwise false and *error names the field.
  bool IsValid(std::string* error) const;
};

}  // namespace physics
