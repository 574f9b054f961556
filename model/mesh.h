#pragma once
/// @file
/// A triangle mesh value (metres, counter-clockwise triangles seen from outside, so normals point
/// out), tessellation of the shape primitives, and PLY reading/writing.

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "model/shapes.h"

namespace model {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  /// Optional per-vertex colour (empty, or one per vertex).
  std::vector<std::array<std::uint8_t, 3>> colors;

  bool empty() const { return triangles.empty(); }
  /// Appends `other` (its colour, or `color` when it has none and this mesh has colours).
  void Append(const TriangleMesh& other);
  /// Gives every vertex the same colour.
  void Paint(std::array<std::uint8_t, 3> color);
  /// The mesh with every vertex mapped by X_AB (this mesh expressed in B, the result in A).
  TriangleMesh Transformed(const Eigen::Isometry3d& X_AB) const;
  /// Unit outward normal of triangle t (zero for a degenerate triangle).
  Eigen::Vector3d FaceNormal(int t) const;
  /// Axis-aligned bounds; both zero for an empty mesh.
  Eigen::AlignedBox3d Bounds() const;
  /// Throws std::invalid_argument if an index is out of range or a vertex is not finite.
  void Validate(const std::string& what) const;
};

/// A closed mesh of `shape` in its frame P. `segments` sets the number of facets around curved
/// surfaces (>= 8); spheres use segments/2 rings.
TriangleMesh Tessellate(const Shape& shape, int segments = 32);

/// Writes binary little-endian PLY (with vertex colours when the mesh has them).
void WritePly(std::ostream& out, const TriangleMesh& mesh);

/// Reads PLY: ascii or binary_little_endian, vertex x/y/z (float or double, other properties
/// skipped), faces as lists (polygons are fanned into triangles). A point cloud PLY gives a mesh
/// with vertices and no triangles. Throws std::runtime_error naming the file and what was wrong.
TriangleMesh ReadPly(const std::string& path);

}  // namespace model
