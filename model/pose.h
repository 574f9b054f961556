#pragma once
/// @file
/// Poses and their text forms. A pose X_AB is an Eigen::Isometry3d (metres); quaternions are
/// written [x, y, z, w] (ROS / REP 103 order) everywhere the project reads or writes them.

#include <array>
#include <string>

#include <Eigen/Geometry>

namespace model {

/// Builds X_AB from a position (m) and a quaternion [x, y, z, w]. The quaternion must be finite
/// with norm within `norm_tol` of 1; smaller errors are normalised. Throws std::invalid_argument
/// naming the bad value otherwise.
Eigen::Isometry3d MakePose(const Eigen::Vector3d& p_AB, const std::array<double, 4>& q_xyzw,
                           double norm_tol = 1e-3);

/// The quaternion of R as [x, y, z, w], with w >= 0 (the sign that makes it unique but for w = 0).
std::array<double, 4> QuaternionXyzw(const Eigen::Matrix3d& R);

/// A rotation that takes +z to `z_axis` and +x to the part of `x_hint` orthogonal to it.
/// Throws std::invalid_argument when either is zero or they are parallel.
Eigen::Matrix3d RotationFromZX(const Eigen::Vector3d& z_axis, const Eigen::Vector3d& x_hint);

/// "p=[x, y, z] q=[x, y, z, w]" with enough digits to paste into a test.
std::string ToString(const Eigen::Isometry3d& X);
std::string ToString(const Eigen::Vector3d& v);

}  // namespace model
