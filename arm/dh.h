#pragma once
// Internal to primgrasp_arm (not installed, not for other modules): the DH transform shared by
// forward and inverse kinematics.

#include <Eigen/Geometry>

#include "arm/arm_model.h"

namespace arm::internal {

/// A_i = Rz(q + theta_offset) · Tz(d) · Tx(a) · Rx(alpha).
Eigen::Isometry3d DhTransform(const DhJoint& joint, double q);

}  // namespace arm::internal
