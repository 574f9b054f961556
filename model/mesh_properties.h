#pragma once
/// @file
/// Properties of a closed triangle mesh taken as a solid of uniform density:
/// enclosed volume, centroid (centre of mass), and the edge topology that says
/// whether it is closed at all.

#include <Eigen/Core>
#include <string>

#include "model/mesh.h"

namespace model {

/// How the triangles of a mesh share their edges. A closed, consistently
/// oriented surface has every edge in exactly two triangles that run along it
/// in opposite directions.
struct MeshTopology {
  int vertices = 0;  ///< Vertices used by at least one triangle.
  int edges = 0;     ///< Distinct undirected edges.
  int triangles = 0;
  int boundary_edges = 0;      ///< In one triangle only (a hole).
  int non_manifold_edges = 0;  ///< In three or more triangles.
  int misoriented_edges =
      0;  ///< In two triangles that run along it the same way.
  int degenerate_triangles =
      0;  ///< Repeated vertex index or area below 1e-14 m^2.

  /// V - E + F: 2 for a closed surface of genus 0 (a sphere), 0 for genus 1 (a
  /// torus, a mug).
  int euler_characteristic() const { return vertices - edges + triangles; }
  /// True when every edge is in exactly two oppositely oriented triangles and
  /// none is degenerate.
  bool closed() const {
    return triangles > 0 && boundary_edges == 0 && non_manifold_edges == 0 &&
           misoriented_edges == 0 && degenerate_triangles == 0;
  }
  std::string ToString() const;
};

MeshTopology AnalyzeTopology(const TriangleMesh& mesh);

/// Volume enclosed by a closed mesh (divergence theorem, m^3): positive when
/// the triangles are counter-clockwise seen from outside, negative when the
/// mesh is inside out. Meaningless for an open mesh.
double SignedVolume(const TriangleMesh& mesh);

/// Centroid of the solid a closed mesh encloses, at uniform density. Throws
/// std::invalid_argument when the enclosed volume is not positive (open,
/// inside-out or flat mesh).
Eigen::Vector3d SolidCentroid(const TriangleMesh& mesh);

}  // namespace model
