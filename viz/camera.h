#pragma once
/// @file
/// A pinhole camera for drawing pictures: pose, intrinsics and image size. No lens distortion.
///
/// Camera frame C (OpenCV convention): +z forward along the optical axis, +x right, +y down in the
/// image. A point p_C with z > 0 lands on pixel coordinates u = fx x/z + cx, v = fy y/z + cy, with
/// the centre of pixel (i, j) (column i, row j) at (u, v) = (i, j); the image spans u in [-0.5,
/// width - 0.5], v in [-0.5, height - 0.5].

#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace viz {

struct Camera {
  /// Pose of the camera frame C in the world W (rotation must be orthonormal).
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  /// Focal lengths and principal point, in pixels.
  double fx = 500, fy = 500, cx = 319.5, cy = 239.5;
  /// Image size in pixels, each in [1, 16384].
  int width = 640, height = 480;

  /// Points nearer than this to the camera plane (z_C < kNearM, metres) are clipped.
  static constexpr double kNearM = 1e-3;

  /// Looks from `eye` at `target` (world, m) with `up` (world direction) pointing as nearly up in
  /// the image as it can; square pixels, principal point at the image centre, so `target` lands on
  /// the centre. Throws std::invalid_argument when eye == target, `up` is zero or parallel to the
  /// view direction, the size is out of range or the fov is not in (0, pi).
  static Camera LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up, int width, int height,
                       double vertical_fov_rad = 0.6);

  /// A view along `view_dir_W` (from the eye toward the scene) at the centre of `bounds`, as near
  /// as it can be while every corner of `bounds` projects inside the image with a margin of 5% of
  /// the image size on each side. A box of zero size is seen from 0.1 m. Throws
  /// std::invalid_argument when `bounds` is empty or not finite, or as LookAt does.
  static Camera Fit(const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& view_dir_W,
                    const Eigen::Vector3d& up_W, int width, int height,
                    double vertical_fov_rad = 0.6);

  /// Pixel coordinates (u, v) of p_W, or nullopt when it is nearer than kNearM (or behind). The
  /// result may lie outside the image.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_W) const;

  /// False (with the reason in *error when non-null) unless intrinsics are finite, fx, fy > 0, the
  /// size is in range and X_WC is a finite rigid transform.
  bool IsValid(std::string* error) const;

  /// "Camera{X_WC=..., fx=..., ...}" with enough digits to paste into a test.
  std::string ToString() const;
};

}  // namespace viz
