#pragma once
/// @file
/// Simplification of a closed triangle mesh by edge collapses ordered by the quadric error metric
/// (Garland and Heckbert, "Surface Simplification Using Quadric Error Metrics", 1997), bounded by
/// a distance: a reconstructed object's surface keeps its shape within that distance with a
/// fraction of its triangles.

#include <string>

#include "model/mesh.h"

namespace model {

/// Settings of SimplifyMesh. Lengths in metres.
struct SimplifyOptions {
  /// The most a kept vertex may lie from any plane of the original triangles merged into its
  /// neighbourhood (the square root of its quadric error, a sum of squared plane distances, so
  /// every one of those distances is at most this). <= 0 disables the simplification.
  double max_error = 0.0005;
  /// A collapse is refused when it turns any remaining triangle's normal by more than this angle
  /// (radians, at most pi / 2), which keeps folds and flipped triangles out.
  double max_normal_turn = 0.7853981633974483;  // 45 degrees
  /// A collapse is refused when it leaves a triangle whose smallest angle is below this (radians),
  /// unless that triangle already had a smaller one: slivers make poor contact normals.
  double min_angle = 0.08726646259971647;  // 5 degrees

  /// False (with the field and the bad value in `error`, if not null) unless max_error is finite,
  /// max_normal_turn in (0, pi / 2] and min_angle in [0, pi / 3).
  bool IsValid(std::string* error) const;
};

/// What SimplifyMesh did.
struct SimplifyResult {
  TriangleMesh mesh;
  int collapses = 0;       ///< Edges collapsed.
  double max_error = 0.0;  ///< Largest quadric error (as a distance) of a collapse made.
  std::string message;     ///< One line for people: the counts before and after.
};

/// Collapses edges of `mesh` (closed and consistently oriented: every edge in exactly two
/// triangles that run along it opposite ways; see model::AnalyzeTopology), cheapest first by the
/// quadric error of the planes of the original triangles around both ends, each to the best of
/// its two ends and its midpoint, while that error is at most options.max_error. A collapse that
/// would make the surface non-manifold (the ends share neighbours other than the two opposite
/// vertices, or an edge of both ends' links: a tetrahedron), turn a triangle by more than
/// max_normal_turn or make a sliver is skipped. Vertex colours are dropped. The result is closed,
/// oriented and of the same Euler characteristic; a mesh that is not closed and oriented (or whose
/// collapses would leave it otherwise), or max_error <= 0, is returned as it is with no collapses
/// and the message says so. Deterministic: ties are broken by vertex index.
/// Throws std::invalid_argument for invalid options or an invalid mesh (TriangleMesh::Validate).
SimplifyResult SimplifyMesh(const TriangleMesh& mesh, const SimplifyOptions& options = {});

}  // namespace model
