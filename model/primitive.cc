#include "model/primitive.h"

#include <sstream>

#include "model/pose.h"

namespace model {

double Volume(const Primitive& primitive) { return Volume(primitive.shape); }

Eigen::Vector3d Centroid_W(const Primitive& primitive) {
  return primitive.X_WP * Centroid(primitive.shape);
}

std::string ToString(const Primitive& primitive) {
  std::ostringstream os;
  os.precision(17);
  os << primitive.name << ": " << ToString(primitive.shape) << " at "
     << ToString(primitive.X_WP);
  if (primitive.inliers) os << " inliers=" << *primitive.inliers;
  if (primitive.rms) os << " rms=" << *primitive.rms;
  return os.str();
}

}  // namespace model
