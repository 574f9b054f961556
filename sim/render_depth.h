#pragma once
/// @file
/// A simulated depth camera: exact ray casting of a scene's primitives into an organized point
/// cloud in the camera's optical frame C (REP 103 optical convention: x right, y down, z forward
/// along the optical axis; metres), with Kinect-like axial noise and a few outliers.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "model/scene.h"

namespace sim {

/// A pinhole camera without distortion. Pixel (u, v) (column, row; 0-based, the centre of the
/// top-left pixel is (0, 0)) looks along d_C = ((u − cx) / fx, (v − cy) / fy, 1).
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  /// Focal lengths in pixels.
  double fx = 525.0;
  double fy = 525.0;
  /// Principal point in pixels.
  double cx = 319.5;
  double cy = 239.5;

  /// False (with the field and the bad value in `error`, if not null) unless 1 <= width, height
  /// <= 10000, fx and fy finite and > 0, cx and cy finite.
  bool IsValid(std::string* error) const;
};

/// Axial depth noise of a structured-light sensor (Nguyen, Izadi, Lovell 2012, Kinect v1):
/// the depth z (m) of each return becomes z + N(0, σ(z)²) with
/// σ(z) = sigma0 + sigma_quadratic · (z − z_offset)², the point moving along its ray. A fraction
/// of returns are outliers instead: their depth becomes z · (1 + U(−outlier_spread,
/// outlier_spread)), still on their ray.
struct DepthNoise {
  bool enabled = true;
  double sigma0 = 0.0012;           // m
  double sigma_quadratic = 0.0019;  // 1/m
  double z_offset = 0.4;            // m
  /// Probability that a return is an outlier, in [0, 1].
  double outlier_fraction = 0.002;
  /// Relative depth range of an outlier, in [0, 1).
  double outlier_spread = 0.25;

  /// σ(z) in metres.
  double Sigma(double z) const {
    return sigma0 + sigma_quadratic * (z - z_offset) * (z - z_offset);
  }
  /// False (with the field and the bad value in `error`, if not null) unless sigma0,
  /// sigma_quadratic >= 0 and z_offset finite, outlier_fraction in [0, 1], outlier_spread in
  /// [0, 1).
  bool IsValid(std::string* error) const;
};

/// A sensor's cloud, single precision as sensors record them. Organized (image-shaped, height > 1):
/// points p_CQ in the camera frame C, row-major (index v · width + u), a pixel whose ray hits
/// nothing holding (NaN, NaN, NaN). Unorganized (height 1, as RenderRays makes): the returns only,
/// in the order of the rays.
struct OrganizedCloud {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points;
  /// Per point, the scene entry the ray hit first: i for scene.objects[i], objects.size() + j for
  /// scene.obstacles[j], −1 for no hit. Not written to files.
  std::vector<int> labels;
  /// The sensor's pose in the frame the points are expressed in (identity when they are in the
  /// sensor's own frame); WritePcd writes it as the PCD VIEWPOINT.
  Eigen::Isometry3d viewpoint = Eigen::Isometry3d::Identity();

  /// Pixels with a return (finite point).
  int CountValid() const;
};

/// The label value for "no hit".
inline constexpr int kNoHit = -1;

/// Renders the primitives of every object and obstacle of `scene` (poses in its frame W; meshes
/// are ignored) seen by a camera with optical frame C at pose X_WC. Each pixel's ray takes the
/// nearest intersection with depth z > 0 over all primitives (occlusion); ties go to the entry
/// listed first. Points are exact up to rounding to float before noise. Noise (if
/// noise.enabled) is drawn from sim::Random(seed) pixel by pixel in row-major order, so the
/// output is a function of the inputs and the seed. Each primitive is culled per ray by its
/// bounding sphere. Throws std::invalid_argument for invalid intrinsics or noise, or a
/// non-finite X_WC.
OrganizedCloud RenderDepth(const model::Scene& scene, const Eigen::Isometry3d& X_WC,
                           const CameraIntrinsics& intrinsics, const DepthNoise& noise,
                           uint64_t seed);

/// Range noise of a scanning laser: each return's range r becomes r + N(0, sigma²) along its ray.
struct RangeNoise {
  bool enabled = true;
  double sigma = 0.002;  // m

  /// False (with the field and the bad value in `error`, if not null) unless sigma is finite and
  /// >= 0.
  bool IsValid(std::string* error) const;
};

/// Casts one ray per entry of `directions_S` (need not be unit; non-zero) from the origin of the
/// sensor frame S at pose X_WS, through the primitives of `scene` (as RenderDepth: nearest hit,
/// ties to the entry listed first), and returns the hits only, in ray order, as an unorganized
/// cloud (width = hits, height 1) in S, with `labels` and a `ray` index per hit in `ray_of_point`
/// when it is not null. Noise (if noise.enabled) moves each point along its ray by
/// N(0, noise.sigma²), drawn from sim::Random(seed) hit by hit in order. Throws
/// std::invalid_argument for invalid noise or a non-finite X_WS.
OrganizedCloud RenderRays(const model::Scene& scene, const Eigen::Isometry3d& X_WS,
                          const std::vector<Eigen::Vector3d>& directions_S, const RangeNoise& noise,
                          uint64_t seed, std::vector<int>* ray_of_point = nullptr);

}  // namespace sim
