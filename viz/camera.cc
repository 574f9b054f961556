#include "viz/camera.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model/pose.h"

namespace viz {
namespace internal {
namespace {

constexpr int kMaxSize = 16384;

void CheckSize(const char* what, int width, int height) {
  if (width < 1 || width > kMaxSize || height < 1 || height > kMaxSize) {
    throw std::invalid_argument(std::string(what) + ": image size must be in [1, " +
                                std::to_string(kMaxSize) + "]; got " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
}

double FocalFromFov(const char* what, int height, double vertical_fov_rad) {
  if (!std::isfinite(vertical_fov_rad) || vertical_fov_rad <= 0 || vertical_fov_rad >= M_PI) {
    throw std::invalid_argument(std::string(what) + ": vertical_fov_rad must be in (0, pi); got " +
                                std::to_string(vertical_fov_rad));
  }
  return 0.5 * height / std::tan(0.5 * vertical_fov_rad);
}

// Rotation R_WC whose columns are the camera axes x (right), y (down), z (forward) in W.
Eigen::Matrix3d CameraRotation(const char* what, const Eigen::Vector3d& forward_W,
                               const Eigen::Vector3d& up_W) {
  constexpr double kParallelTol = 1e-9;  // |z x up| below this: no usable "right" direction
  if (!forward_W.allFinite() || forward_W.norm() == 0) {
    throw std::invalid_argument(std::string(what) +
                                ": view direction must be finite, non-zero; got " +
                                model::ToString(forward_W));
  }
  if (!up_W.allFinite() || up_W.norm() == 0) {
    throw std::invalid_argument(std::string(what) + ": up must be finite, non-zero; got " +
                                model::ToString(up_W));
  }
  const Eigen::Vector3d z = forward_W.normalized();
  const Eigen::Vector3d right = z.cross(up_W.normalized());
  if (right.norm() < kParallelTol) {
    throw std::invalid_argument(std::string(what) + ": up " + model::ToString(up_W) +
                                " is parallel to the view direction " + model::ToString(forward_W));
  }
  const Eigen::Vector3d x = right.normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

}  // namespace
}  // namespace internal

Camera Camera::LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                      const Eigen::Vector3d& up, int width, int height, double vertical_fov_rad) {
  internal::CheckSize("Camera::LookAt", width, height);
  const double f = internal::FocalFromFov("Camera::LookAt", height, vertical_fov_rad);
  if (!eye.allFinite() || !target.allFinite() || eye == target) {
    throw std::invalid_argument(
        "Camera::LookAt: eye and target must be finite and distinct; got eye " +
        model::ToString(eye) + ", target " + model::ToString(target));
  }
  Camera c;
  c.X_WC = Eigen::Isometry3d::Identity();
  c.X_WC.linear() = internal::CameraRotation("Camera::LookAt", target - eye, up);
  c.X_WC.translation() = eye;
  c.fx = c.fy = f;
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  c.width = width;
  c.height = height;
  return c;
}

Camera Camera::Fit(const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& view_dir_W,
                   const Eigen::Vector3d& up_W, int width, int height, double vertical_fov_rad) {
  constexpr double kMargin = 0.05;        // of the image size, each side
  constexpr double kPointDistance = 0.1;  // m, for a box of zero size
  internal::CheckSize("Camera::Fit", width, height);
  const double f = internal::FocalFromFov("Camera::Fit", height, vertical_fov_rad);
  if (bounds.isEmpty() || !bounds.min().allFinite() || !bounds.max().allFinite()) {
    throw std::invalid_argument("Camera::Fit: bounds must be non-empty and finite; got min " +
                                model::ToString(bounds.min()) + ", max " +
                                model::ToString(bounds.max()));
  }
  const Eigen::Matrix3d R_WC = internal::CameraRotation("Camera::Fit", view_dir_W, up_W);
  const Eigen::Vector3d centre = bounds.center();
  // Largest tangent of the half-angles a point may subtend and still be inside the margin.
  const double tan_x = (1 - 2 * kMargin) * 0.5 * width / f;
  const double tan_y = (1 - 2 * kMargin) * 0.5 * height / f;
  // A corner q (camera axes, relative to the centre) at eye distance d has depth d + q.z; it is
  // inside when |q.x| <= tan_x (d + q.z) and |q.y| <= tan_y (d + q.z).
  double d = 0;
  double max_depth_extent = 0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner = bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
    const Eigen::Vector3d q = R_WC.transpose() * (corner - centre);
    d = std::max({d, std::abs(q.x()) / tan_x - q.z(), std::abs(q.y()) / tan_y - q.z()});
    max_depth_extent = std::max(max_depth_extent, -q.z());
  }
  // Keep every corner in front of the near plane.
  d = std::max(d, max_depth_extent + 2 * kNearM);
  if (bounds.diagonal().norm() == 0) d = kPointDistance;
  const Eigen::Vector3d eye = centre - d * R_WC.col(2);
  return LookAt(eye, centre, -R_WC.col(1), width, height, vertical_fov_rad);
}

std::optional<Eigen::Vector2d> Camera::Project(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_C = X_WC.inverse() * p_W;
  if (!(p_C.z() >= kNearM)) return std::nullopt;
  return Eigen::Vector2d(fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy);
}

bool Camera::IsValid(std::string* error) const {
  constexpr double kRotationTol = 1e-6;  // orthonormality, well above round-off of a composed pose
  std::string why;
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0)) {
    why = "fx and fy must be finite and > 0";
  } else if (!std::isfinite(cx) || !std::isfinite(cy)) {
    why = "cx and cy must be finite";
  } else if (width < 1 || width > internal::kMaxSize || height < 1 || height > internal::kMaxSize) {
    why = "width and height must be in [1, " + std::to_string(internal::kMaxSize) + "]";
  } else if (!X_WC.matrix().allFinite() ||
             !(X_WC.linear().transpose() * X_WC.linear())
                  .isApprox(Eigen::Matrix3d::Identity(), kRotationTol) ||
             X_WC.linear().determinant() < 0) {
    why = "X_WC must be a finite rigid transform";
  }
  if (why.empty()) return true;
  if (error) *error = why + "; got " + ToString();
  return false;
}

std::string Camera::ToString() const {
  std::ostringstream s;
  s.precision(17);
  s << "Camera{X_WC=" << model::ToString(X_WC) << ", fx=" << fx << ", fy=" << fy << ", cx=" << cx
    << ", cy=" << cy << ", width=" << width << ", height=" << height << "}";
  return s.str();
}

}  // namespace viz
