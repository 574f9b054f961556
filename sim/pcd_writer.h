#pragma once
/// @file
/// Writes an OrganizedCloud as a PCD file (the Point Cloud Library's format, v0.7).

#include <iosfwd>
#include <string>

#include "sim/render_depth.h"

namespace sim {

/// Writes `cloud` as binary PCD v0.7: FIELDS x y z, float32 little-endian, WIDTH and HEIGHT as
/// the cloud's (organized when height > 1), VIEWPOINT from cloud.viewpoint (translation, then the
/// unit quaternion w x y z with w >= 0, shortest exact decimals; "0 0 0 1 0 0 0" for identity),
/// NaN for pixels without a return. Labels are not written. Throws std::invalid_argument when
/// points.size() != width · height or the viewpoint is not finite.
void WritePcd(std::ostream& out, const OrganizedCloud& cloud);

/// WritePcd to `path` atomically (model/atomic_file.h): on any failure nothing is written and
/// std::runtime_error names the file.
void WritePcd(const OrganizedCloud& cloud, const std::string& path);

}  // namespace sim
