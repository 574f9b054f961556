// The simulated depth camera: geometry (depth, silhouette, occlusion, no-hit pixels), exactness
// on every primitive, the noise model's statistics, determinism, and input checks.

#include "sim/render_depth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "model/pose.h"
#include "sim/random.h"
#include "tests/common/test_util.h"
#include "tests/sim/sim_test_util.h"

namespace sim {
namespace {

using V = Eigen::Vector3d;

model::SceneObject Entry(const std::string& name, const model::Shape& shape,
                         const Eigen::Isometry3d& X_WP) {
  model::SceneObject o;
  o.name = name;
  o.primitives.push_back({name, shape, X_WP, std::nullopt, std::nullopt});
  return o;
}

Eigen::Isometry3d At(const V& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

DepthNoise NoNoise() {
  DepthNoise n;
  n.enabled = false;
  return n;
}

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

// A sphere on the optical axis: the centre pixels' depth is the ray's analytic entry point, and
// exactly the pixels whose ray is within asin(r / D) of the axis are hit; the rest are NaN.
TEST(RenderDepthTest, SphereOnAxisHasAnalyticDepthAndSilhouette) {
  constexpr double kDepthTol = 1e-6;    // float output at 1 m (ulp 6e-8)
  constexpr double kEdgeSkipPx = 0.01;  // pixels this close to the analytic circle are not judged
  const double D = 1.0, r = 0.1;
  model::Scene scene;
  scene.objects.push_back(Entry("ball", model::Sphere(r), At(V(0, 0, D))));
  const CameraIntrinsics K;
  const OrganizedCloud c = RenderDepth(scene, kIdentity, K, NoNoise(), 0);
  ASSERT_EQ(c.width, 640);
  ASSERT_EQ(c.height, 480);
  ASSERT_EQ(c.points.size(), 640u * 480u);
  // Pixel (320, 240): t^2 |d|^2 - 2 t D + D^2 - r^2 = 0, nearest root.
  const V d((320 - K.cx) / K.fx, (240 - K.cy) / K.fy, 1);
  const double t = (D - std::sqrt(D * D - d.squaredNorm() * (D * D - r * r))) / d.squaredNorm();
  const Eigen::Vector3f& p = c.points[240 * 640 + 320];
  EXPECT_NEAR(p.z(), t, kDepthTol);
  EXPECT_NEAR(p.x(), t * d.x(), kDepthTol);
  const double radius_px = K.fx * std::tan(std::asin(r / D));  // 52.76 px
  int judged = 0, hits = 0;
  for (int v = 0; v < c.height; ++v) {
    for (int u = 0; u < c.width; ++u) {
      const size_t i = static_cast<size_t>(v) * c.width + u;
      const double rho = std::hypot(u - K.cx, v - K.cy);
      hits += c.points[i].allFinite() ? 1 : 0;
      if (std::abs(rho - radius_px) < kEdgeSkipPx) continue;
      ++judged;
      const bool inside = rho < radius_px;
      ASSERT_EQ(c.points[i].allFinite(), inside) << "pixel " << u << ", " << v;
      ASSERT_EQ(c.labels[i], inside ? 0 : kNoHit);
      if (!inside) {
        EXPECT_TRUE(std::isnan(c.points[i].x()) && std::isnan(c.points[i].z()));
      }
    }
  }
  EXPECT_GT(judged, 307000);
  EXPECT_NEAR(hits, M_PI * radius_px * radius_px, 2 * M_PI * radius_px);  // the disc's area
  EXPECT_EQ(c.CountValid(), hits);
}

TEST(RenderDepthTest, NothingBehindTheCameraIsSeen) {
  model::Scene scene;
  scene.objects.push_back(Entry("ball", model::Sphere(0.3), At(V(0, 0, -1))));
  const OrganizedCloud c = RenderDepth(scene, kIdentity, {}, NoNoise(), 0);
  EXPECT_EQ(c.CountValid(), 0);
}

// A small sphere in front of a large one on the same axis hides it inside its own silhouette;
// outside it the large one shows; the labels say which.
TEST(RenderDepthTest, NearestHitWinsSoFrontObjectsOcclude) {
  model::Scene scene;
  scene.objects.push_back(Entry("back", model::Sphere(0.2), At(V(0, 0, 1.5))));
  scene.objects.push_back(Entry("front", model::Sphere(0.05), At(V(0, 0, 0.8))));
  const CameraIntrinsics K;
  const OrganizedCloud c = RenderDepth(scene, kIdentity, K, NoNoise(), 0);
  const double front_px = K.fx * std::tan(std::asin(0.05 / 0.8));
  const double back_px = K.fx * std::tan(std::asin(0.2 / 1.5));
  int front = 0, back = 0;
  for (int v = 0; v < c.height; ++v) {
    for (int u = 0; u < c.width; ++u) {
      const size_t i = static_cast<size_t>(v) * c.width + u;
      const double rho = std::hypot(u - K.cx, v - K.cy);
      if (rho < front_px - 0.5) {
        ASSERT_EQ(c.labels[i], 1);
        EXPECT_LT(c.points[i].z(), 0.8);
        ++front;
      } else if (rho > front_px + 0.5 && rho < back_px - 0.5) {
        ASSERT_EQ(c.labels[i], 0);
        EXPECT_GT(c.points[i].z(), 1.5 - 0.2 - 1e-6);
        ++back;
      }
    }
  }
  // The discs' areas, less the half-pixel rims left out above.
  EXPECT_NEAR(front, M_PI * std::pow(front_px - 0.5, 2), 2 * M_PI * front_px);
  EXPECT_NEAR(back, M_PI * (std::pow(back_px - 0.5, 2) - std::pow(front_px + 0.5, 2)),
              2 * M_PI * (front_px + back_px));
}

// One of each primitive in a random pose before a wall: every noise-free return lies on a
// surface of the entry its label names, and every entry is seen.
TEST(RenderDepthTest, NoiseFreePointsLieOnTheTrueSurfaces) {
  constexpr double kOnSurface = 1e-6;  // float output
  Random random(11);
  const auto rotation = [&] {
    Eigen::Quaterniond q(random.Normal(), random.Normal(), random.Normal(), random.Normal());
    return q.normalized().toRotationMatrix();
  };
  model::Scene scene;
  scene.frame = "world";
  scene.objects.push_back(
      Entry("sphere", model::Sphere(0.04), At(V(-0.15, -0.1, 0.8), rotation())));
  scene.objects.push_back(
      Entry("cylinder", model::Cylinder(0.03, 0.15), At(V(0.15, -0.1, 0.8), rotation())));
  scene.objects.push_back(
      Entry("cone", model::Cone(0.05, 0.12), At(V(-0.15, 0.1, 0.8), rotation())));
  scene.objects.push_back(
      Entry("box", model::Box(0.06, 0.1, 0.14), At(V(0.15, 0.1, 0.8), rotation())));
  scene.obstacles.push_back(Entry("wall", model::Box(3, 3, 0.1), At(V(0, 0, 1.3))));
  // The camera somewhere off the origin: points come out in C.
  const Eigen::Isometry3d X_WC =
      At(V(0.02, -0.03, 0.05), Eigen::AngleAxisd(0.05, V(1, 1, 0).normalized()).matrix());
  const OrganizedCloud c = RenderDepth(scene, X_WC, {}, NoNoise(), 0);
  std::vector<int> count(5, 0);
  double worst = 0;
  for (size_t i = 0; i < c.points.size(); ++i) {
    ASSERT_EQ(c.points[i].allFinite(), c.labels[i] != kNoHit);
    if (c.labels[i] == kNoHit) continue;
    ++count[c.labels[i]];
    const model::SceneObject& e = c.labels[i] < 4 ? scene.objects[c.labels[i]] : scene.obstacles[0];
    worst = std::max(worst, sim_test::SurfaceDistance(e, X_WC * c.points[i].cast<double>()));
  }
  EXPECT_LT(worst, kOnSurface);
  for (int k = 0; k < 5; ++k) EXPECT_GT(count[k], 500) << "entry " << k;
  EXPECT_EQ(c.CountValid(), 640 * 480);  // the wall fills the view
}

// A wall 1 m ahead: depth residuals have the standard deviation sigma(1 m), zero mean, and move
// the point along its ray only.
TEST(RenderDepthTest, AxialNoiseHasKinectSigma) {
  constexpr double kSigmaRelTol = 0.03;  // the std of 307,200 samples is within 0.13% (1 sd)
  model::Scene scene;
  scene.obstacles.push_back(Entry("wall", model::Box(4, 4, 0.2), At(V(0, 0, 1.1))));
  DepthNoise noise;
  noise.outlier_fraction = 0;
  const CameraIntrinsics K;
  const OrganizedCloud c = RenderDepth(scene, kIdentity, K, noise, 5);
  const double sigma = noise.Sigma(1.0);
  EXPECT_NEAR(sigma, 0.0012 + 0.0019 * 0.36, 1e-15);
  double sum = 0, sum2 = 0;
  for (int v = 0; v < c.height; ++v) {
    for (int u = 0; u < c.width; ++u) {
      const Eigen::Vector3f& p = c.points[static_cast<size_t>(v) * c.width + u];
      const double e = p.z() - 1.0;
      sum += e;
      sum2 += e * e;
      ASSERT_NEAR(p.x() / p.z(), (u - K.cx) / K.fx, 1e-6);  // still on the pixel's ray
      ASSERT_NEAR(p.y() / p.z(), (v - K.cy) / K.fy, 1e-6);
    }
  }
  const double n = static_cast<double>(c.points.size());
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd, sigma, kSigmaRelTol * sigma);
  EXPECT_NEAR(mean, 0, 5 * sigma / std::sqrt(n));
}

// Outliers come at the requested rate: with outlier_fraction f, about f · (1 − 10σ / (spread·z))
// of the returns are farther than 10σ from the true depth.
TEST(RenderDepthTest, OutliersComeAtTheRequestedRate) {
  model::Scene scene;
  scene.obstacles.push_back(Entry("wall", model::Box(4, 4, 0.2), At(V(0, 0, 1.1))));
  DepthNoise noise;
  noise.outlier_fraction = 0.005;
  const OrganizedCloud c = RenderDepth(scene, kIdentity, {}, noise, 9);
  const double sigma = noise.Sigma(1.0);
  int far = 0;
  for (const auto& p : c.points) far += std::abs(p.z() - 1.0) > 10 * sigma ? 1 : 0;
  const double n = static_cast<double>(c.points.size());
  const double q = noise.outlier_fraction * (1 - 10 * sigma / noise.outlier_spread);
  EXPECT_NEAR(far, q * n, 5 * std::sqrt(q * n));  // 5 binomial standard deviations
  for (const auto& p : c.points) {
    EXPECT_LE(std::abs(p.z() - 1.0), noise.outlier_spread + 1e-6);
  }
}

TEST(RenderDepthTest, SameSeedSameCloudOtherSeedDiffers) {
  model::Scene scene;
  scene.objects.push_back(Entry("ball", model::Sphere(0.1), At(V(0, 0, 0.9))));
  const DepthNoise noise;
  const OrganizedCloud a = RenderDepth(scene, kIdentity, {}, noise, 42);
  const OrganizedCloud b = RenderDepth(scene, kIdentity, {}, noise, 42);
  const OrganizedCloud d = RenderDepth(scene, kIdentity, {}, noise, 43);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(a.points[0])),
            0);
  EXPECT_EQ(a.labels, d.labels);  // noise moves depths, never which surface was hit
  EXPECT_NE(std::memcmp(a.points.data(), d.points.data(), a.points.size() * sizeof(a.points[0])),
            0);
}

TEST(RenderDepthTest, InvalidInputsNameTheField) {
  const model::Scene scene;
  CameraIntrinsics K;
  K.fx = -1;
  EXPECT_THROW_MESSAGE(RenderDepth(scene, kIdentity, K, {}, 0),
                       "fx must be finite and > 0; got -1");
  K = CameraIntrinsics();
  K.width = 0;
  EXPECT_THROW_MESSAGE(RenderDepth(scene, kIdentity, K, {}, 0), "width .* got 0");
  DepthNoise n;
  n.outlier_fraction = 1.5;
  EXPECT_THROW_MESSAGE(RenderDepth(scene, kIdentity, {}, n, 0), "outlier_fraction .* got 1.5");
  n = DepthNoise();
  n.sigma0 = std::nan("");
  EXPECT_THROW_MESSAGE(RenderDepth(scene, kIdentity, {}, n, 0), "sigma0");
  Eigen::Isometry3d X = kIdentity;
  X.translation().x() = std::nan("");
  EXPECT_THROW_MESSAGE(RenderDepth(scene, X, {}, {}, 0), "X_WC must be finite");
}

// RenderRays along the camera's pixel rays gives RenderDepth's returns, in order, without NaN;
// its range noise moves points along their rays by the stated sigma.
TEST(RenderRaysTest, MatchesTheCameraAlongItsRaysAndAddsRangeNoise) {
  model::Scene scene;
  scene.objects.push_back(Entry("ball", model::Sphere(0.1), At(V(0.02, -0.01, 1.0))));
  CameraIntrinsics K;
  K.width = 80;
  K.height = 60;
  K.fx = K.fy = 60;
  K.cx = 39.5;
  K.cy = 29.5;
  DepthNoise off;
  off.enabled = false;
  const OrganizedCloud image = RenderDepth(scene, Eigen::Isometry3d::Identity(), K, off, 0);
  std::vector<Eigen::Vector3d> rays;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) rays.emplace_back((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
  RangeNoise exact;
  exact.enabled = false;
  std::vector<int> ray_of_point;
  const OrganizedCloud scan =
      RenderRays(scene, Eigen::Isometry3d::Identity(), rays, exact, 0, &ray_of_point);
  EXPECT_EQ(scan.height, 1);
  ASSERT_EQ(scan.width, image.CountValid());
  ASSERT_EQ(ray_of_point.size(), scan.points.size());
  for (size_t k = 0; k < scan.points.size(); ++k) {
    EXPECT_EQ(scan.points[k], image.points[ray_of_point[k]]);
    EXPECT_EQ(scan.labels[k], 0);
  }
  RangeNoise noise;
  noise.sigma = 0.002;
  const OrganizedCloud noisy = RenderRays(scene, Eigen::Isometry3d::Identity(), rays, noise, 7);
  ASSERT_EQ(noisy.points.size(), scan.points.size());
  double sum2 = 0;
  for (size_t k = 0; k < scan.points.size(); ++k) {
    const Eigen::Vector3d a = scan.points[k].cast<double>(), b = noisy.points[k].cast<double>();
    EXPECT_LT(a.normalized().cross(b.normalized()).norm(), 1e-6);  // on the same ray
    sum2 += (b.norm() - a.norm()) * (b.norm() - a.norm());
  }
  EXPECT_NEAR(std::sqrt(sum2 / scan.points.size()), 0.002, 0.0003);
  noise.sigma = -1;
  EXPECT_THROW(RenderRays(scene, Eigen::Isometry3d::Identity(), rays, noise, 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace sim
