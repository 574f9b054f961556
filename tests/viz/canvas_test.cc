#include "viz/canvas.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/mesh.h"
#include "model/shapes.h"
#include "tests/common/test_util.h"

namespace viz {
namespace {

// Supersampled edges are blends over about one output pixel; the pinhole edge itself is exact.
constexpr double kEdgeTolPx = 1.0;
const Color kBackground{245, 245, 245};

model::TriangleMesh BoxAt(const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = centre;
  return model::Tessellate(model::Box(size)).Transformed(X);
}

// The camera at (0, 0, 1) looking down -z at the origin, +x right, +y up in the image.
Camera FrontCamera(int width = 160, int height = 120) {
  return Camera::LookAt(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(),
                        width, height, 0.8);
}

struct PixelBox {
  int x_min, x_max, y_min, y_max, count;
};

// Bounds of the pixels that differ from the background.
PixelBox Painted(const Image& image) {
  PixelBox b{image.width, -1, image.height, -1, 0};
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.At(x, y) == kBackground) continue;
      b.x_min = std::min(b.x_min, x);
      b.x_max = std::max(b.x_max, x);
      b.y_min = std::min(b.y_min, y);
      b.y_max = std::max(b.y_max, y);
      ++b.count;
    }
  }
  return b;
}

TEST(CanvasTest, BoxFromTheFrontFillsThePinholeRectangle) {
  const Camera camera = FrontCamera();
  const Eigen::Vector3d size(0.2, 0.1, 0.3);
  Canvas canvas(camera, kBackground);
  canvas.DrawMesh(BoxAt(size, Eigen::Vector3d::Zero()), Color{200, 60, 40});
  const Image image = canvas.Finish();
  // Front face at z = 0.15, depth 0.85; its corners project to the pixel rectangle below.
  const double depth = 1 - size.z() / 2;
  const double u_lo = camera.cx - camera.fx * size.x() / 2 / depth;
  const double u_hi = camera.cx + camera.fx * size.x() / 2 / depth;
  const double v_lo = camera.cy - camera.fy * size.y() / 2 / depth;
  const double v_hi = camera.cy + camera.fy * size.y() / 2 / depth;
  const PixelBox b = Painted(image);
  EXPECT_NEAR(b.x_min, u_lo, kEdgeTolPx);
  EXPECT_NEAR(b.x_max, u_hi, kEdgeTolPx);
  EXPECT_NEAR(b.y_min, v_lo, kEdgeTolPx);
  EXPECT_NEAR(b.y_max, v_hi, kEdgeTolPx);
  // Filled solid: every pixel well inside is painted, in the box's hue (red dominant).
  for (int y = static_cast<int>(std::ceil(v_lo + kEdgeTolPx)); y <= v_hi - kEdgeTolPx; ++y) {
    for (int x = static_cast<int>(std::ceil(u_lo + kEdgeTolPx)); x <= u_hi - kEdgeTolPx; ++x) {
      const Color c = image.At(x, y);
      ASSERT_TRUE(c.r > c.g && c.g > 0 && c.r > c.b) << x << ", " << y << ": " << c.ToString();
    }
  }
}

TEST(CanvasTest, NearObjectHidesFarOneWhateverTheDrawingOrder) {
  const Camera camera = FrontCamera();
  const model::TriangleMesh near = BoxAt({0.1, 0.1, 0.1}, {0, 0, 0.2});
  const model::TriangleMesh far = BoxAt({0.4, 0.4, 0.1}, {0, 0, -0.3});
  for (const bool near_first : {true, false}) {
    Canvas canvas(camera, kBackground);
    if (near_first) canvas.DrawMesh(near, Color{220, 0, 0});
    canvas.DrawMesh(far, Color{0, 0, 220});
    if (!near_first) canvas.DrawMesh(near, Color{220, 0, 0});
    const Image image = canvas.Finish();
    const Color centre = image.At(80, 60);
    EXPECT_GT(centre.r, 100) << "near_first " << near_first << ": " << centre.ToString();
    EXPECT_EQ(centre.b, 0) << "near_first " << near_first << ": " << centre.ToString();
    // Beside the near box the far one shows.
    const Color side = image.At(80 + 15, 60);
    EXPECT_GT(side.b, 100) << side.ToString();
    EXPECT_EQ(side.r, 0) << side.ToString();
  }
}

TEST(CanvasTest, TriangleBehindTheCameraDrawsNothing) {
  const Camera camera = FrontCamera();
  model::TriangleMesh tri;
  // World z > 1 is behind the camera at z = 1 looking down -z; this one would cover the image if it
  // were mirrored through the camera.
  tri.vertices = {{-1, -1, 1.5}, {1, -1, 1.5}, {0, 1, 1.5}};
  tri.triangles = {{0, 1, 2}};
  Canvas canvas(camera, kBackground);
  canvas.DrawMesh(tri, Color{0, 0, 0});
  EXPECT_EQ(Painted(canvas.Finish()).count, 0);
}

TEST(CanvasTest, TriangleThroughTheCameraPlaneDrawsOnlyItsFrontPart) {
  // A floor 0.2 m below the camera, reaching from 1 m behind it to 5 m in front. Only the part in
  // front is seen, all below the horizon (v > cy), reaching the bottom edge.
  const Camera camera = FrontCamera();
  model::TriangleMesh floor;
  floor.vertices = {{-3, -0.2, 2}, {3, -0.2, 2}, {3, -0.2, -4}, {-3, -0.2, -4}};
  floor.triangles = {{0, 1, 2}, {0, 2, 3}};
  Canvas canvas(camera, kBackground);
  canvas.DrawMesh(floor, Color{60, 120, 60});
  const Image image = canvas.Finish();
  const PixelBox b = Painted(image);
  // The far edge at depth 5 m: v = cy + fy 0.2 / 5.
  EXPECT_NEAR(b.y_min, camera.cy + camera.fy * 0.2 / 5, kEdgeTolPx);
  EXPECT_EQ(b.y_max, image.height - 1);
  EXPECT_EQ(b.x_min, 0);
  EXPECT_EQ(b.x_max, image.width - 1);
}

TEST(CanvasTest, TranslucentMeshBlendsHalfwayWithWhatIsBehind) {
  const Camera camera = FrontCamera();
  const model::TriangleMesh box = BoxAt({0.2, 0.2, 0.2}, Eigen::Vector3d::Zero());
  Canvas opaque(camera, kBackground), translucent(camera, kBackground);
  opaque.DrawMesh(box, Color{20, 40, 200});
  translucent.DrawMesh(box, Color{20, 40, 200}, 0.5);
  const Color o = opaque.Finish().At(80, 60), t = translucent.Finish().At(80, 60);
  constexpr double kRoundTol = 1.0;  // two roundings to 8 bits
  EXPECT_NEAR(t.r, 0.5 * o.r + 0.5 * kBackground.r, kRoundTol);
  EXPECT_NEAR(t.g, 0.5 * o.g + 0.5 * kBackground.g, kRoundTol);
  EXPECT_NEAR(t.b, 0.5 * o.b + 0.5 * kBackground.b, kRoundTol);
}

TEST(CanvasTest, TranslucentMeshBehindAnOpaqueOneIsHidden) {
  const Camera camera = FrontCamera();
  Canvas alone(camera, kBackground), both(camera, kBackground);
  alone.DrawMesh(BoxAt({0.1, 0.1, 0.1}, {0, 0, 0.2}), Color{220, 0, 0});
  both.DrawMesh(BoxAt({0.4, 0.4, 0.1}, {0, 0, -0.3}), Color{0, 0, 220}, 0.5);
  both.DrawMesh(BoxAt({0.1, 0.1, 0.1}, {0, 0, 0.2}), Color{220, 0, 0});
  EXPECT_EQ(alone.Finish().At(80, 60), both.Finish().At(80, 60));
}

TEST(CanvasTest, VertexColoursAreUsedUnlessAColourIsGiven) {
  const Camera camera = FrontCamera();
  model::TriangleMesh box = BoxAt({0.2, 0.2, 0.2}, Eigen::Vector3d::Zero());
  box.Paint({0, 200, 0});
  Canvas own(camera, kBackground), forced(camera, kBackground);
  own.DrawMesh(box);
  forced.DrawMesh(box, Color{200, 0, 0});
  const Color g = own.Finish().At(80, 60), r = forced.Finish().At(80, 60);
  EXPECT_TRUE(g.g > 100 && g.r == 0 && g.b == 0) << g.ToString();
  EXPECT_TRUE(r.r > 100 && r.g == 0 && r.b == 0) << r.ToString();
}

TEST(CanvasTest, PointsKeepTheirColourAndAreDepthTested) {
  const Camera camera = FrontCamera();
  Canvas canvas(camera, kBackground);
  canvas.DrawMesh(BoxAt({0.2, 0.2, 0.02}, Eigen::Vector3d::Zero()), Color{100, 100, 100});
  // In front of the box at the image centre, and behind it a little to the side.
  const Eigen::Vector3d in_front(0, 0, 0.1), behind(0.05, 0, -0.1);
  canvas.DrawPoints({in_front, behind}, {Color{250, 0, 0}, Color{0, 0, 250}}, 1);
  const Image image = canvas.Finish();
  EXPECT_EQ(image.At(80, 60), (Color{250, 0, 0}));
  const auto uv = camera.Project(behind);
  ASSERT_TRUE(uv.has_value());
  const Color hidden =
      image.At(static_cast<int>(std::lround(uv->x())), static_cast<int>(std::lround(uv->y())));
  EXPECT_EQ(hidden.b, hidden.r) << hidden.ToString();
}

TEST(CanvasTest, BallHasThePinholeSilhouetteRadius) {
  const Camera camera = FrontCamera(200, 200);
  const double r = 0.1;
  Canvas canvas(camera, kBackground);
  canvas.DrawBall(Eigen::Vector3d::Zero(), r, Color{40, 160, 40});
  const PixelBox b = Painted(canvas.Finish());
  // Silhouette of a sphere at distance d: a circle of radius f r / sqrt(d^2 - r^2) pixels. The
  // tessellation is inscribed (24 facets: up to 1 - cos(pi/24) = 0.9% smaller).
  const double expected = camera.fx * r / std::sqrt(1 - r * r);
  const double tol = kEdgeTolPx + 0.009 * expected;
  EXPECT_NEAR(0.5 * (b.x_max - b.x_min + 1), expected, tol);
  EXPECT_NEAR(0.5 * (b.y_max - b.y_min + 1), expected, tol);
}

TEST(CanvasTest, ArrowIsAsThickAsAskedAndWidensAtTheHead) {
  const Camera camera = FrontCamera(200, 100);
  const int thickness = 4;
  Canvas canvas(camera, kBackground);
  canvas.DrawArrow(Eigen::Vector3d(-0.3, 0, 0), Eigen::Vector3d(0.3, 0, 0), Color{0, 0, 0},
                   thickness);
  const Image image = canvas.Finish();
  const auto column_count = [&](double x_W) {
    const int x = static_cast<int>(std::lround(camera.Project(Eigen::Vector3d(x_W, 0, 0))->x()));
    int n = 0;
    double coverage = 0;  // partly covered edge pixels count by how dark they are
    for (int y = 0; y < image.height; ++y) {
      const Color c = image.At(x, y);
      if (c == kBackground) continue;
      ++n;
      coverage += 1.0 - std::min(1.0, c.r / 245.0);
    }
    return std::make_pair(n, coverage);
  };
  constexpr double kThicknessTol = 1.0;  // edges sampled 2x2 per pixel; the shaft is a 16-gon
  EXPECT_NEAR(column_count(0.0).second, thickness, kThicknessTol);
  EXPECT_GT(column_count(0.155).first, 2 * thickness);  // the head base is 2.5 times as wide
  EXPECT_LE(column_count(-0.25).first, thickness + 2);
}

TEST(CanvasTest, TextIsDrawnAtItsCornerOnly) {
  const Camera camera = FrontCamera(200, 100);
  Canvas canvas(camera, kBackground);
  canvas.DrawText("Title", 10, 20);
  const PixelBox b = Painted(canvas.Finish());
  EXPECT_GT(b.count, 20);
  EXPECT_GE(b.x_min, 9);  // anti-aliasing may touch the pixel before the corner
  EXPECT_GE(b.y_min, 19);
  EXPECT_LT(b.y_max, 20 + 25);
  EXPECT_LT(b.x_max, 10 + 80);
}

TEST(CanvasTest, FinishLeavesTheCanvasAsItWas) {
  Canvas canvas(FrontCamera(), kBackground);
  canvas.DrawMesh(BoxAt({0.2, 0.2, 0.2}, Eigen::Vector3d::Zero()), Color{20, 40, 200}, 0.4);
  canvas.DrawText("x", 5, 5);
  const Image first = canvas.Finish();
  EXPECT_EQ(first.rgb, canvas.Finish().rgb);
  EXPECT_EQ(first.width, 160);
  EXPECT_EQ(first.height, 120);
}

TEST(CanvasTest, BadInputIsRejectedWithTheValue) {
  Canvas canvas(FrontCamera(), kBackground);
  const model::TriangleMesh box = BoxAt({0.2, 0.2, 0.2}, Eigen::Vector3d::Zero());
  EXPECT_THROW_MESSAGE(canvas.DrawMesh(box, Color{}, 0.0), "opacity must be in \\(0, 1\\]");
  model::TriangleMesh broken = box;
  broken.triangles.push_back({0, 1, 99});
  EXPECT_THROW_MESSAGE(canvas.DrawMesh(broken), "vertex index 99");
  EXPECT_THROW_MESSAGE(canvas.DrawPoints({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()},
                                         {Color{}, Color{}, Color{}}),
                       "need 1 colour or one per point \\(2\\); got 3");
  EXPECT_THROW_MESSAGE(canvas.DrawBall(Eigen::Vector3d::Zero(), -1, Color{}), "radius -1");
  EXPECT_THROW_MESSAGE(Canvas(FrontCamera(), kBackground, 9), "supersampling must be in");
  Camera bad = FrontCamera();
  bad.fy = 0;
  EXPECT_THROW_MESSAGE(Canvas{bad}, "Canvas: fx and fy must be finite");
}

}  // namespace
}  // namespace viz
