#pragma once
/// @file
/// Stage 1 of perception: read a recorded cloud (PCD or PLY) into a PointCloud in metres.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "perception/point_cloud.h"

namespace perception {

/// How LoadCloud treats the file's length unit.
struct LoadOptions {
  /// "m": the file is in metres; "mm": in millimetres (scaled by 1e-3); "auto" (default): decided
  /// from the data (see DetectUnits).
  std::string units = "auto";

  /// False (with a reason in `error`, if not null) unless `units` is "m", "mm" or "auto".
  bool IsValid(std::string* error) const;
};

/// What LoadCloud read and what it did to it.
struct LoadResult {
  /// The finite points, in metres, in the frame the file was recorded in (the sensor frame C for
  /// camera clouds, or e.g. a robot's z-up world frame; a PCD VIEWPOINT is never applied).
  PointCloud cloud;
  /// The PCD VIEWPOINT's origin in metres: where the sensor was in the points' frame. Not set for
  /// PLY files and for the origin itself (every PCD writer's default, "0 0 0 1 0 0 0").
  std::optional<Eigen::Vector3d> sensor_origin;
  /// One colour [r, g, b] per point of `cloud` (same order) when the file has an `rgb` or `rgba`
  /// field of 4 bytes (PCL's packing: blue in the lowest byte; a PLY's red/green/blue properties
  /// come through PCL as such a field); empty otherwise. Only for drawing: nothing downstream
  /// reads it.
  std::vector<std::array<std::uint8_t, 3>> colors;
  /// The VIEWPOINT's orientation as written (identity for PLY). Not used: writers disagree on
  /// its convention (the PCL mug scene's is 180 degrees about x for points in the optical frame).
  Eigen::Quaterniond sensor_orientation = Eigen::Quaterniond::Identity();
  /// "m" or "mm": the unit the file was read as (given, or detected when units == "auto").
  std::string units_detected;
  /// Points in the file (PCD: width * height; PLY: vertices), finite or not.
  size_t points_read = 0;
  /// Points with a NaN or Inf coordinate, dropped.
  size_t non_finite_dropped = 0;
  /// Finite points with a coordinate beyond kMaxCoordinate, dropped (sentinel values, garbage).
  size_t far_dropped = 0;
  /// True when the file is an organized (image-shaped, height > 1) PCD.
  bool organized = false;
  /// The file's width and height (PLY: vertices x 1).
  int width = 0;
  int height = 0;
  /// One line for people: file, format, counts, units and why.
  std::string message;
};

/// Reads a cloud from `path`:
/// - `.pcd` (ascii, binary, binary_compressed; organized or not; fields in any order, with extra
///   fields such as `label` or `rgba` ignored; x/y/z as float or double) through PCL;
/// - `.ply` (ascii or binary_little_endian; a point cloud, or a mesh whose vertices are taken)
///   through model::ReadPly.
/// Points with a non-finite coordinate, or one beyond kMaxCoordinate, are dropped and counted.
/// Units: see DetectUnits.
/// Throws std::invalid_argument for invalid options and std::runtime_error naming the file and
/// the fault when it is missing, unreadable, empty, truncated, garbled, has no x/y/z, or holds no
/// finite point.
LoadResult LoadCloud(const std::string& path, const LoadOptions& options = {});

/// The "auto" units rule, in the file's own units: the cloud is millimetres iff its bounding-box
/// diagonal exceeds kMmMinDiagonal (20) AND the median nearest-neighbour spacing exceeds
/// kMmMinSpacing (0.05); otherwise metres. A tabletop depth-camera cloud in metres spans < 10 with
/// ~0.001 spacing; the same in millimetres spans hundreds to thousands with ~1 spacing. Clouds the
/// rule misreads (a > 20 m scene with > 5 cm spacing, a < 20 mm object) need explicit units.
/// The spacing is the median over up to 1000 evenly strided points of the distance to the nearest
/// other point (coincident duplicates skipped). Returns "m" for fewer than 2 points.
/// Also reports the two statistics when the pointers are not null.
std::string DetectUnits(const PointCloud& cloud, double* diagonal = nullptr,
                        double* median_spacing = nullptr);

/// The most point data (bytes, as the file's fields declare them) a cloud file may ask for; a
/// header that declares more, or more than the file's size can hold, is refused before any
/// allocation.
inline constexpr size_t kMaxCloudBytes = size_t{1} << 30;

/// The largest coordinate magnitude a point may have, in the file's units: a million kilometres
/// in metres, far past any sensor. Points beyond it are dropped (LoadResult::far_dropped): near
/// float's limit the spans FLANN's k-d tree computes overflow, and it aborts on an assertion.
inline constexpr double kMaxCoordinate = 1e9;

inline constexpr double kMmMinDiagonal = 20.0;
inline constexpr double kMmMinSpacing = 0.05;

}  // namespace perception
