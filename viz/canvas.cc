#include "viz/canvas.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "model/pose.h"
#include "model/shapes.h"

namespace viz {
namespace internal {
namespace {

// Lighting, as fractions of the surface colour. The key light sits above-left of the camera so that
// faces of different orientation differ in brightness; the headlight keeps faces turned away from
// the key light readable.
constexpr double kAmbient = 0.30;
constexpr double kKey = 0.55;
constexpr double kHead = 0.25;
const Eigen::Vector3d kToKeyLight_C = Eigen::Vector3d(-0.5, -0.8, -1.0).normalized();
const Eigen::Vector3f kDefaultMeshRgb(200, 200, 200);
constexpr int kBallSegments = 24;
constexpr int kArrowSegments = 16;

// Colour and depth at the (possibly supersampled) render resolution. inv_z = 1 / z_C, 0 where
// nothing was drawn, so a larger value is nearer.
struct Buffer {
  int width = 0, height = 0;
  std::vector<float> inv_z;
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint8_t> solid;  // 1 where the nearest thing is a triangle (not a point)
  // Pixels written so far: [x_min, x_max] x [y_min, y_max]; empty when x_min > x_max.
  int x_min = 0, x_max = -1, y_min = 0, y_max = -1;

  Buffer(int w, int h, Color fill) : width(w), height(h), inv_z(static_cast<size_t>(w) * h, 0.f) {
    rgb.resize(3 * inv_z.size());
    solid.assign(inv_z.size(), 0);
    for (size_t i = 0; i < rgb.size(); i += 3) {
      rgb[i] = fill.r;
      rgb[i + 1] = fill.g;
      rgb[i + 2] = fill.b;
    }
    x_min = w;
    y_min = h;
  }
  void Touch(int x0, int x1, int y0, int y1) {
    x_min = std::min(x_min, x0);
    x_max = std::max(x_max, x1);
    y_min = std::min(y_min, y0);
    y_max = std::max(y_max, y1);
  }
};

// Rounds to the nearest byte, saturating; NaN gives 0.
std::uint8_t ToByte(float v) {
  if (!(v > 0)) return 0;
  return v >= 255 ? 255 : static_cast<std::uint8_t>(v + 0.5f);
}

struct Vertex {
  Eigen::Vector3d p_C;
  Eigen::Vector3f rgb;
};

struct ScreenVertex {
  double u, v, inv_z;
  Eigen::Vector3f rgb_over_z;  // rgb / z, interpolated linearly in the image
};

// Fills the pixels whose centres lie inside the projected triangle (either winding) where it is
// nearer than what the buffer holds. `shade` scales the colour.
void RasterTriangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c,
                    float shade, const std::optional<Eigen::Vector3f>& flat_color, Buffer* buf) {
  // Twice the signed area; edge function E(p, q, P) = (q - p) x (P - p).
  const double area = (b.u - a.u) * (c.v - a.v) - (b.v - a.v) * (c.u - a.u);
  if (!(std::abs(area) > 1e-12)) return;  // degenerate (or NaN) in the image
  const double u_lo = std::max(0.0, std::ceil(std::min({a.u, b.u, c.u})));
  const double u_hi = std::min(buf->width - 1.0, std::floor(std::max({a.u, b.u, c.u})));
  const double v_lo = std::max(0.0, std::ceil(std::min({a.v, b.v, c.v})));
  const double v_hi = std::min(buf->height - 1.0, std::floor(std::max({a.v, b.v, c.v})));
  if (!(u_lo <= u_hi && v_lo <= v_hi)) return;
  const int x0 = static_cast<int>(u_lo), x1 = static_cast<int>(u_hi);
  const int y0 = static_cast<int>(v_lo), y1 = static_cast<int>(v_hi);
  const double inv_area = 1.0 / area;
  // Barycentric weight of vertex k = E(next, next-next, P) / area, linear in P = (x, y).
  struct Edge {
    double dx, dy, c;
  };
  const auto make_edge = [inv_area](const ScreenVertex& p, const ScreenVertex& q) {
    const double dx = -(q.v - p.v) * inv_area;
    const double dy = (q.u - p.u) * inv_area;
    return Edge{dx, dy, -(dx * p.u + dy * p.v)};
  };
  const Edge ea = make_edge(b, c), eb = make_edge(c, a), ec = make_edge(a, b);
  constexpr double kInsideTol = -1e-9;  // closes hairline cracks between adjacent triangles
  bool written = false;
  // One colour for the whole triangle when its vertices agree (the common case): no per-pixel
  // colour interpolation.
  const bool flat = flat_color.has_value();
  std::array<std::uint8_t, 3> flat_rgb{};
  if (flat) {
    for (int k = 0; k < 3; ++k) flat_rgb[k] = ToByte(shade * (*flat_color)[k]);
  }
  for (int y = y0; y <= y1; ++y) {
    double wa = ea.dx * x0 + ea.dy * y + ea.c;
    double wb = eb.dx * x0 + eb.dy * y + eb.c;
    double wc = ec.dx * x0 + ec.dy * y + ec.c;
    for (int x = x0; x <= x1; ++x, wa += ea.dx, wb += eb.dx, wc += ec.dx) {
      if (wa < kInsideTol || wb < kInsideTol || wc < kInsideTol) continue;
      const double iz = wa * a.inv_z + wb * b.inv_z + wc * c.inv_z;
      const size_t i = static_cast<size_t>(y) * buf->width + x;
      if (!(iz > buf->inv_z[i])) continue;
      buf->inv_z[i] = static_cast<float>(iz);
      buf->solid[i] = 1;
      written = true;
      std::uint8_t* out = &buf->rgb[3 * i];
      if (flat) {
        out[0] = flat_rgb[0];
        out[1] = flat_rgb[1];
        out[2] = flat_rgb[2];
        continue;
      }
      const Eigen::Vector3f rgb =
          (static_cast<float>(wa) * a.rgb_over_z + static_cast<float>(wb) * b.rgb_over_z +
           static_cast<float>(wc) * c.rgb_over_z) *
          (shade / static_cast<float>(iz));
      out[0] = ToByte(rgb[0]);
      out[1] = ToByte(rgb[1]);
      out[2] = ToByte(rgb[2]);
    }
  }
  if (written) buf->Touch(x0, x1, y0, y1);
}

// Keeps the part of triangle (a, b, c) with z_C >= near: a polygon of 0, 3 or 4 vertices.
int ClipNear(const std::array<Vertex, 3>& in, std::array<Vertex, 4>* out) {
  const double near = Camera::kNearM;
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    const Vertex& p = in[k];
    const Vertex& q = in[(k + 1) % 3];
    const bool p_in = p.p_C.z() >= near, q_in = q.p_C.z() >= near;
    if (p_in) (*out)[n++] = p;
    if (p_in != q_in) {
      const double t = (near - p.p_C.z()) / (q.p_C.z() - p.p_C.z());
      Vertex m{p.p_C + t * (q.p_C - p.p_C), p.rgb + static_cast<float>(t) * (q.rgb - p.rgb)};
      m.p_C.z() = near;
      (*out)[n++] = m;
    }
  }
  return n;
}

float Shade(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  Eigen::Vector3d n = (b - a).cross(c - a);
  const Eigen::Vector3d centroid = (a + b + c) / 3;
  const double n_len = n.norm(), c_len = centroid.norm();
  if (!(n_len > 0) || !(c_len > 0)) return static_cast<float>(kAmbient);
  n /= n_len;
  const Eigen::Vector3d to_eye = -centroid / c_len;
  if (n.dot(to_eye) < 0) n = -n;  // the side we see
  return static_cast<float>(kAmbient + kKey * std::max(0.0, n.dot(kToKeyLight_C)) +
                            kHead * n.dot(to_eye));
}

void RasterMesh(const Camera& camera, const model::TriangleMesh& mesh_W,
                const std::optional<Color>& color, Buffer* buf) {
  const Eigen::Isometry3d X_CW = camera.X_WC.inverse();
  std::vector<Eigen::Vector3d> p_C(mesh_W.vertices.size());
  for (size_t i = 0; i < p_C.size(); ++i) p_C[i] = X_CW * mesh_W.vertices[i];
  const bool per_vertex = !color && !mesh_W.colors.empty();
  const Eigen::Vector3f uniform =
      color ? Eigen::Vector3f(color->r, color->g, color->b) : kDefaultMeshRgb;
  const auto vertex_rgb = [&](int i) {
    if (!per_vertex) return uniform;
    const auto& c = mesh_W.colors[i];
    return Eigen::Vector3f(c[0], c[1], c[2]);
  };
  std::array<Vertex, 4> poly;
  std::array<ScreenVertex, 4> screen;
  for (const Eigen::Vector3i& t : mesh_W.triangles) {
    const std::array<Vertex, 3> tri = {Vertex{p_C[t[0]], vertex_rgb(t[0])},
                                       Vertex{p_C[t[1]], vertex_rgb(t[1])},
                                       Vertex{p_C[t[2]], vertex_rgb(t[2])}};
    if (tri[0].p_C.z() < Camera::kNearM && tri[1].p_C.z() < Camera::kNearM &&
        tri[2].p_C.z() < Camera::kNearM) {
      continue;
    }
    const int n = ClipNear(tri, &poly);
    if (n < 3) continue;
    const float shade = Shade(tri[0].p_C, tri[1].p_C, tri[2].p_C);
    for (int k = 0; k < n; ++k) {
      const double iz = 1.0 / poly[k].p_C.z();
      screen[k] = {camera.fx * poly[k].p_C.x() * iz + camera.cx,
                   camera.fy * poly[k].p_C.y() * iz + camera.cy, iz,
                   poly[k].rgb * static_cast<float>(iz)};
    }
    std::optional<Eigen::Vector3f> flat_color;
    if (tri[0].rgb == tri[1].rgb && tri[0].rgb == tri[2].rgb) flat_color = tri[0].rgb;
    for (int k = 1; k + 1 < n; ++k) {
      RasterTriangle(screen[0], screen[k], screen[k + 1], shade, flat_color, buf);
    }
  }
}

// The same view at `factor` times the resolution; pixel centres stay consistent, so pixel (i, j) of
// the output covers pixels [f i, f i + f) x [f j, f j + f) of the scaled image.
Camera Scaled(const Camera& c, int factor) {
  Camera s = c;
  s.fx *= factor;
  s.fy *= factor;
  s.cx = (c.cx + 0.5) * factor - 0.5;
  s.cy = (c.cy + 0.5) * factor - 0.5;
  s.width *= factor;
  s.height *= factor;
  return s;
}

// A rotation taking +z to the unit vector `dir`.
Eigen::Matrix3d RotationToZ(const Eigen::Vector3d& dir) {
  Eigen::Index axis = 0;
  dir.cwiseAbs().minCoeff(&axis);  // the world axis furthest from parallel
  return model::RotationFromZX(dir, Eigen::Vector3d::Unit(axis));
}

// Solid pixels next to something at least kOutlineJump (relative) farther away are darkened, so
// silhouettes and overlaps read at once even between surfaces of one colour and shade.
constexpr float kOutlineJump = 0.02f;   // relative depth step: 1 cm at 0.5 m
constexpr float kOutlineShade = 0.35f;  // the outline's brightness relative to the surface

bool IsEdge(const Buffer& buf, int x, int y) {
  const size_t i = static_cast<size_t>(y) * buf.width + x;
  if (!buf.solid[i]) return false;
  const float farther = buf.inv_z[i] * (1 - kOutlineJump);
  return (x > 0 && buf.inv_z[i - 1] < farther) ||
         (x + 1 < buf.width && buf.inv_z[i + 1] < farther) ||
         (y > 0 && buf.inv_z[i - buf.width] < farther) ||
         (y + 1 < buf.height && buf.inv_z[i + buf.width] < farther);
}

void Outline(const Buffer& buf, std::vector<std::uint8_t>* rgb) {
  for (int y = buf.y_min; y <= buf.y_max; ++y) {
    for (int x = buf.x_min; x <= buf.x_max; ++x) {
      if (!IsEdge(buf, x, y)) continue;
      const size_t i = static_cast<size_t>(y) * buf.width + x;
      for (int k = 0; k < 3; ++k) (*rgb)[3 * i + k] = ToByte(kOutlineShade * (*rgb)[3 * i + k]);
    }
  }
}

// Averages factor x factor blocks of `rgb` (laid out as `buf`) into `out`, rounding to nearest;
// with `outline`, edge pixels of `buf` count darkened.
void Downsample(const Buffer& buf, const std::vector<std::uint8_t>& rgb, int factor, bool outline,
                Image* out) {
  const int n = factor * factor;
  for (int y = 0; y < out->height; ++y) {
    for (int x = 0; x < out->width; ++x) {
      // Whether this block can hold an edge at all (outside the drawn bounds it cannot).
      const bool check = outline && x * factor + factor - 1 >= buf.x_min &&
                         x * factor <= buf.x_max && y * factor + factor - 1 >= buf.y_min &&
                         y * factor <= buf.y_max;
      float sum[3] = {0, 0, 0};
      for (int sy = y * factor; sy < (y + 1) * factor; ++sy) {
        for (int sx = x * factor; sx < (x + 1) * factor; ++sx) {
          const std::uint8_t* p = &rgb[3 * (static_cast<size_t>(sy) * buf.width + sx)];
          const float w = check && IsEdge(buf, sx, sy) ? kOutlineShade : 1.f;
          sum[0] += w * p[0];
          sum[1] += w * p[1];
          sum[2] += w * p[2];
        }
      }
      std::uint8_t* q = &out->rgb[3 * (static_cast<size_t>(y) * out->width + x)];
      for (int k = 0; k < 3; ++k) q[k] = ToByte(sum[k] / n);
    }
  }
}

struct Layer {
  model::TriangleMesh mesh_W;
  std::optional<Color> color;
  double opacity;
  double centre_depth;
};

struct Text {
  std::string text;
  int x, y;
  double scale;
  Color color;
};

}  // namespace
}  // namespace internal

struct Canvas::Impl {
  Camera camera;  // output
  Camera render;  // supersampled
  int supersampling;
  Color background;
  internal::Buffer opaque;
  std::vector<internal::Layer> layers;
  std::vector<internal::Text> texts;
  model::TriangleMesh unit_sphere = model::Tessellate(model::Sphere(1.0), internal::kBallSegments);

  Impl(const Camera& c, Color bg, int ss)
      : camera(c),
        render(internal::Scaled(c, ss)),
        supersampling(ss),
        background(bg),
        opaque(render.width, render.height, bg) {}
};

Canvas::Canvas(const Camera& camera, Color background, int supersampling) {
  std::string error;
  if (!camera.IsValid(&error)) throw std::invalid_argument("Canvas: " + error);
  if (supersampling < 1 || supersampling > 4) {
    throw std::invalid_argument("Canvas: supersampling must be in [1, 4]; got " +
                                std::to_string(supersampling));
  }
  impl_ = std::make_unique<Impl>(camera, background, supersampling);
}

Canvas::~Canvas() = default;
Canvas::Canvas(Canvas&&) noexcept = default;
Canvas& Canvas::operator=(Canvas&&) noexcept = default;

const Camera& Canvas::camera() const { return impl_->camera; }

void Canvas::DrawMesh(const model::TriangleMesh& mesh_W, std::optional<Color> color,
                      double opacity) {
  if (!(opacity > 0 && opacity <= 1)) {
    throw std::invalid_argument("Canvas::DrawMesh: opacity must be in (0, 1]; got " +
                                std::to_string(opacity));
  }
  mesh_W.Validate("Canvas::DrawMesh");
  if (mesh_W.empty()) return;
  if (opacity < 1) {
    const Eigen::Vector3d centre_C = impl_->camera.X_WC.inverse() * mesh_W.Bounds().center();
    impl_->layers.push_back({mesh_W, color, opacity, centre_C.z()});
    return;
  }
  internal::RasterMesh(impl_->render, mesh_W, color, &impl_->opaque);
}

void Canvas::DrawPoints(const std::vector<Eigen::Vector3d>& p_W, const std::vector<Color>& colors,
                        int radius_px) {
  if (colors.size() != 1 && colors.size() != p_W.size()) {
    throw std::invalid_argument("Canvas::DrawPoints: need 1 colour or one per point (" +
                                std::to_string(p_W.size()) + "); got " +
                                std::to_string(colors.size()));
  }
  if (radius_px < 0) {
    throw std::invalid_argument("Canvas::DrawPoints: radius_px must be >= 0; got " +
                                std::to_string(radius_px));
  }
  const Camera& cam = impl_->render;
  internal::Buffer& buf = impl_->opaque;
  const Eigen::Isometry3d X_CW = cam.X_WC.inverse();
  const double r = (radius_px + 0.5) * impl_->supersampling;
  const double r2 = r * r;
  for (size_t k = 0; k < p_W.size(); ++k) {
    if (!p_W[k].allFinite()) continue;
    const Eigen::Vector3d p_C = X_CW * p_W[k];
    if (p_C.z() < Camera::kNearM) continue;
    const double u = cam.fx * p_C.x() / p_C.z() + cam.cx;
    const double v = cam.fy * p_C.y() / p_C.z() + cam.cy;
    const double u_lo = std::max(0.0, std::ceil(u - r)),
                 u_hi = std::min(cam.width - 1.0, std::floor(u + r));
    const double v_lo = std::max(0.0, std::ceil(v - r)),
                 v_hi = std::min(cam.height - 1.0, std::floor(v + r));
    if (!(u_lo <= u_hi && v_lo <= v_hi)) continue;
    const float iz = static_cast<float>(1.0 / p_C.z());
    const Color c = colors.size() == 1 ? colors[0] : colors[k];
    const int x0 = static_cast<int>(u_lo), x1 = static_cast<int>(u_hi);
    const int y0 = static_cast<int>(v_lo), y1 = static_cast<int>(v_hi);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        if ((x - u) * (x - u) + (y - v) * (y - v) > r2) continue;
        const size_t i = static_cast<size_t>(y) * buf.width + x;
        if (!(iz > buf.inv_z[i])) continue;
        buf.inv_z[i] = iz;
        buf.solid[i] = 0;
        buf.rgb[3 * i] = c.r;
        buf.rgb[3 * i + 1] = c.g;
        buf.rgb[3 * i + 2] = c.b;
      }
    }
    buf.Touch(x0, x1, y0, y1);
  }
}

void Canvas::DrawBall(const Eigen::Vector3d& p_W, double radius_m, Color color) {
  if (!p_W.allFinite() || !std::isfinite(radius_m) || radius_m <= 0) {
    throw std::invalid_argument("Canvas::DrawBall: need a finite centre and radius > 0; got " +
                                model::ToString(p_W) + ", radius " + std::to_string(radius_m));
  }
  model::TriangleMesh ball = impl_->unit_sphere;
  for (auto& v : ball.vertices) v = p_W + radius_m * v;
  internal::RasterMesh(impl_->render, ball, color, &impl_->opaque);
}

void Canvas::DrawArrow(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, Color color,
                       int thickness_px) {
  if (!from_W.allFinite() || !to_W.allFinite()) {
    throw std::invalid_argument("Canvas::DrawArrow: ends must be finite; got " +
                                model::ToString(from_W) + " to " + model::ToString(to_W));
  }
  if (thickness_px < 1) {
    throw std::invalid_argument("Canvas::DrawArrow: thickness_px must be >= 1; got " +
                                std::to_string(thickness_px));
  }
  const Eigen::Vector3d d = to_W - from_W;
  const double length = d.norm();
  if (!(length > 0)) return;
  const Camera& cam = impl_->camera;
  const double mid_depth = (cam.X_WC.inverse() * (0.5 * (from_W + to_W))).z();
  if (mid_depth < Camera::kNearM) return;
  const double r = 0.5 * thickness_px * mid_depth / cam.fy;
  const double head = std::min(0.25 * length, 16 * r);
  const Eigen::Vector3d dir = d / length;
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
  X_WA.linear() = internal::RotationToZ(dir);
  X_WA.translation() = from_W + 0.5 * (length - head) * dir;
  model::TriangleMesh arrow =
      model::Tessellate(model::Cylinder(r, length - head), internal::kArrowSegments)
          .Transformed(X_WA);
  X_WA.translation() = from_W + (length - 0.5 * head) * dir;
  arrow.Append(
      model::Tessellate(model::Cone(2.5 * r, head), internal::kArrowSegments).Transformed(X_WA));
  internal::RasterMesh(impl_->render, arrow, color, &impl_->opaque);
}

void Canvas::DrawText(const std::string& text, int x_px, int y_px, double scale, Color color) {
  if (!std::isfinite(scale) || scale <= 0) {
    throw std::invalid_argument("Canvas::DrawText: scale must be finite and > 0; got " +
                                std::to_string(scale));
  }
  impl_->texts.push_back({text, x_px, y_px, scale, color});
}

Image Canvas::Finish() const {
  const internal::Buffer& opaque = impl_->opaque;
  const Camera& cam = impl_->camera;
  Image image = Image::Filled(cam.width, cam.height, impl_->background);
  if (impl_->layers.empty()) {
    internal::Downsample(opaque, opaque.rgb, impl_->supersampling, /*outline=*/true, &image);
  } else {
    // Opaque picture with its outlines, then the translucent layers far to near (ties keep the
    // drawing order).
    std::vector<std::uint8_t> rgb = opaque.rgb;
    internal::Outline(opaque, &rgb);
    std::vector<const internal::Layer*> order;
    for (const auto& l : impl_->layers) order.push_back(&l);
    std::stable_sort(order.begin(), order.end(), [](const auto* a, const auto* b) {
      return a->centre_depth > b->centre_depth;
    });
    internal::Buffer buf(opaque.width, opaque.height, impl_->background);
    for (const internal::Layer* layer : order) {
      std::fill(buf.inv_z.begin(), buf.inv_z.end(), 0.f);
      buf.x_min = buf.width;
      buf.x_max = -1;
      buf.y_min = buf.height;
      buf.y_max = -1;
      internal::RasterMesh(impl_->render, layer->mesh_W, layer->color, &buf);
      const float a = static_cast<float>(layer->opacity);
      for (int y = buf.y_min; y <= buf.y_max; ++y) {
        for (int x = buf.x_min; x <= buf.x_max; ++x) {
          const size_t i = static_cast<size_t>(y) * buf.width + x;
          if (!(buf.inv_z[i] > opaque.inv_z[i])) continue;
          for (int k = 0; k < 3; ++k) {
            rgb[3 * i + k] = internal::ToByte(a * buf.rgb[3 * i + k] + (1 - a) * rgb[3 * i + k]);
          }
        }
      }
    }
    internal::Downsample(opaque, rgb, impl_->supersampling, /*outline=*/false, &image);
  }

  cv::Mat out(image.height, image.width, CV_8UC3, image.rgb.data());  // writes into `image`
  for (const internal::Text& t : impl_->texts) {
    const int font = cv::FONT_HERSHEY_SIMPLEX;
    const int thickness = std::max(1, static_cast<int>(std::lround(1.6 * t.scale)));
    const cv::Scalar color(t.color.r, t.color.g, t.color.b);  // `out` is RGB
    // Lines split at '\n'; each line's cap height below the previous line's descenders.
    int baseline = 0;
    const int cap = cv::getTextSize("H", font, t.scale, thickness, &baseline).height;
    const int step = cap + baseline + static_cast<int>(std::lround(8 * t.scale));
    std::istringstream lines(t.text);
    std::string line;
    for (int y = t.y; std::getline(lines, line); y += step) {
      cv::putText(out, line, cv::Point(t.x, y + cap), font, t.scale, color, thickness, cv::LINE_AA);
    }
  }

  return image;
}

}  // namespace viz
