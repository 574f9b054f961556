#pragma once
/// @file
/// A headless 3D canvas: shaded, depth-buffered solids, point splats, balls, arrows and text, drawn
/// in software into an image in memory (no display needed).
///
/// Everything but text goes through one z-buffer, so near things hide far ones whatever the order
/// of the calls. Solids are lit flat per triangle by a key light above-left of the camera plus a
/// weaker headlight and ambient, and seen from both sides; opaque solids get a dark outline where
/// they stand in front of something at least 2% farther away (silhouettes, overlaps). Points are
/// unlit and not outlined. Geometry nearer than Camera::kNearM is clipped. The picture is rendered
/// at `supersampling` times the resolution and averaged down, which anti-aliases edges. Output
/// depends only on the calls, not on timing.

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/mesh.h"
#include "viz/camera.h"
#include "viz/image.h"

namespace viz {

class Canvas {
 public:
  /// Throws std::invalid_argument unless camera.IsValid() and supersampling is in [1, 4].
  explicit Canvas(const Camera& camera, Color background = {245, 245, 245}, int supersampling = 2);
  ~Canvas();
  Canvas(Canvas&&) noexcept;
  Canvas& operator=(Canvas&&) noexcept;

  const Camera& camera() const;

  /// Draws the triangles of `mesh_W` (world frame). With `color`, every triangle has it; without,
  /// the mesh's per-vertex colours are interpolated across each triangle (grey when it has none).
  /// `opacity` in (0, 1]: below 1 the mesh is a translucent layer, of which only the nearest
  /// surface is blended over whatever lies behind it; layers are composited far to near (by the
  /// depth of their centre) in Finish(). Throws std::invalid_argument for an invalid mesh
  /// (model::TriangleMesh::Validate) or opacity outside (0, 1].
  void DrawMesh(const model::TriangleMesh& mesh_W, std::optional<Color> color = std::nullopt,
                double opacity = 1.0);

  /// Draws each point as an unlit disc of radius `radius_px` + 0.5 output pixels (0: one pixel) at
  /// the point's depth. `colors` has one colour per point, or one for all. Points that are not
  /// finite are skipped. Throws std::invalid_argument for other sizes of `colors` or radius_px < 0.
  void DrawPoints(const std::vector<Eigen::Vector3d>& p_W, const std::vector<Color>& colors,
                  int radius_px = 1);

  /// A shaded sphere. Throws std::invalid_argument unless radius_m is finite and > 0 and p_W is
  /// finite.
  void DrawBall(const Eigen::Vector3d& p_W, double radius_m, Color color);

  /// A shaded solid arrow (round shaft and cone head, head 25% of the length but no more than 8
  /// shaft diameters), depth-tested like any solid. The shaft is `thickness_px` pixels thick at the
  /// arrow's middle; the head is 2.5 times as wide. Does nothing when from == to or the middle is
  /// behind the camera. Throws std::invalid_argument for non-finite ends or thickness_px < 1.
  void DrawArrow(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, Color color,
                 int thickness_px = 3);

  /// Text on top of everything, its top-left corner at pixel (x_px, y_px) of the output image, in
  /// OpenCV's Hershey simplex font with `scale` 1 about 22 px tall (ASCII only; other bytes show as
  /// '?'). Throws std::invalid_argument unless scale is finite and > 0.
  void DrawText(const std::string& text, int x_px, int y_px, double scale = 0.6,
                Color color = {30, 30, 30});

  /// The picture so far: translucent layers composited, averaged down to the camera's size, text
  /// drawn. Does not change the canvas; drawing may go on after it.
  Image Finish() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace viz
