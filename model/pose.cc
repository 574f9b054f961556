#include "model/pose.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace model {

Eigen::Isometry3d MakePose(const Eigen::Vector3d& p_AB, const std::array<double, 4>& q_xyzw,
                           double norm_tol) {
  Eigen::Quaterniond q(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]);
  const double n = q.norm();
  if (!std::isfinite(n) || std::abs(n - 1.0) > norm_tol) {
    std::ostringstream os;
    os.precision(17);
    os << "orientation: quaternion [x, y, z, w] must have norm 1 (within " << norm_tol << "); got ["
       << q_xyzw[0] << ", " << q_xyzw[1] << ", " << q_xyzw[2] << ", " << q_xyzw[3] << "] of norm "
       << n;
    throw std::invalid_argument(os.str());
  }
  if (!p_AB.allFinite()) {
    throw std::invalid_argument("position: must be finite; got " + ToString(p_AB));
  }
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = p_AB;
  return X;
}

std::array<double, 4> QuaternionXyzw(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return {q.x(), q.y(), q.z(), q.w()};
}

Eigen::Matrix3d RotationFromZX(const Eigen::Vector3d& z_axis, const Eigen::Vector3d& x_hint) {
  const double zn = z_axis.norm();
  if (!(zn > 0) || !std::isfinite(zn)) {
    throw std::invalid_argument("RotationFromZX: z axis must be non-zero; got " + ToString(z_axis));
  }
  const Eigen::Vector3d z = z_axis / zn;
  Eigen::Vector3d x = x_hint - x_hint.dot(z) * z;
  const double xn = x.norm();
  if (!(xn > 1e-12 * std::max(1.0, x_hint.norm()))) {
    throw std::invalid_argument("RotationFromZX: x hint " + ToString(x_hint) +
                                " is zero or parallel to z axis " + ToString(z_axis));
  }
  x /= xn;
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

std::string ToString(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os.precision(17);
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

std::string ToString(const Eigen::Isometry3d& X) {
  const auto q = QuaternionXyzw(X.linear());
  std::ostringstream os;
  os.precision(17);
  os << "p=" << ToString(Eigen::Vector3d(X.translation())) << " q=[" << q[0] << ", " << q[1] << ", "
     << q[2] << ", " << q[3] << "]";
  return os.str();
}

}  // namespace model
