#include "model/shapes.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model/overloaded.h"

namespace model {
namespace internal {
namespace {

double Checked(const char* type, const char* field, double value) {
  if (!std::isfinite(value) || !(value > 0)) {
    std::ostringstream os;
    os.precision(17);
    os << type << ": " << field << " must be finite and > 0; got " << value;
    throw std::invalid_argument(os.str());
  }
  return value;
}

std::string Format(const char* head, std::initializer_list<std::pair<const char*, double>> kv) {
  std::ostringstream os;
  os.precision(17);
  os << head << "(";
  bool first = true;
  for (const auto& [k, v] : kv) {
    os << (first ? "" : ", ") << k << "=" << v;
    first = false;
  }
  os << ")";
  return os.str();
}

}  // namespace
}  // namespace internal

using internal::Checked;
using internal::Format;

Sphere::Sphere(double radius) : radius_(Checked("Sphere", "radius", radius)) {}
std::string Sphere::ToString() const { return Format("Sphere", {{"radius", radius_}}); }

Cylinder::Cylinder(double radius, double height)
    : radius_(Checked("Cylinder", "radius", radius)),
      height_(Checked("Cylinder", "height", height)) {}
std::string Cylinder::ToString() const {
  return Format("Cylinder", {{"radius", radius_}, {"height", height_}});
}

Cone::Cone(double radius, double height)
    : radius_(Checked("Cone", "radius", radius)), height_(Checked("Cone", "height", height)) {}
std::string Cone::ToString() const {
  return Format("Cone", {{"radius", radius_}, {"height", height_}});
}

Box::Box(double size_x, double size_y, double size_z)
    : size_(Checked("Box", "size[0]", size_x), Checked("Box", "size[1]", size_y),
            Checked("Box", "size[2]", size_z)) {}
std::string Box::ToString() const {
  return Format("Box", {{"x", size_.x()}, {"y", size_.y()}, {"z", size_.z()}});
}

std::string TypeName(const Shape& shape) {
  return std::visit(Overloaded{[](const Sphere&) { return "sphere"; },
                               [](const Cylinder&) { return "cylinder"; },
                               [](const Cone&) { return "cone"; },
                               [](const Box&) { return "box"; }},
                    shape);
}

std::string ToString(const Shape& shape) {
  return std::visit([](const auto& s) { return s.ToString(); }, shape);
}

double Volume(const Shape& shape) {
  return std::visit(
      Overloaded{
          [](const Sphere& s) { return 4.0 / 3.0 * M_PI * std::pow(s.radius(), 3); },
          [](const Cylinder& c) { return M_PI * c.radius() * c.radius() * c.height(); },
          [](const Cone& c) { return M_PI * c.radius() * c.radius() * c.height() / 3.0; },
          [](const Box& b) { return b.size().prod(); }},
      shape);
}

Eigen::Vector3d Centroid(const Shape& shape) {
  if (const auto* c = std::get_if<Cone>(&shape)) {
    return Eigen::Vector3d(0, 0, -c->height() / 4.0);
  }
  return Eigen::Vector3d::Zero();
}

double BoundingRadius(const Shape& shape) {
  return std::visit(
      Overloaded{[](const Sphere& s) { return s.radius(); },
                 [](const Cylinder& c) { return std::hypot(c.radius(), c.height() / 2); },
                 [](const Cone& c) { return std::hypot(c.radius(), c.height() / 2); },
                 [](const Box& b) { return 0.5 * b.size().norm(); }},
      shape);
}

}  // namespace model
