#pragma once
/// @file
/// Stage 6 of perception: a closed triangle mesh of one object, for grasp testing, from its
/// cluster points and its fitted primitives. A single view sees about half of an object; the
/// hidden half is completed from the primitives' symmetry (docs/perception.md, "Mesh").

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "model/mesh.h"
#include "model/primitive.h"
#include "perception/point_cloud.h"

namespace perception {

/// Settings of BuildObjectMesh. Lengths in metres.
struct ObjectMeshOptions {
  /// Edge of the grid the implicit surface is sampled on; the mesh's detail. Raised (and said in
  /// the message) when the object would need more than max_grid_vertices grid vertices.
  double cell_size = 0.004;
  /// Upper bound on the grid's vertex count (time and memory grow with it).
  int max_grid_vertices = 400000;
  /// The implicit function at a grid vertex blends the oriented planes of the completed points
  /// within this distance; 0 uses max(2 × cell_size, fill_radius + cell_size), so that this band
  /// around the completed points has no gap. Grid vertices farther from every point are outside
  /// when connected to the grid's boundary through such vertices, otherwise inside.
  double blend_radius = 0.0;
  /// Width of the Gaussian weight of that blend; 0 uses 1.5 × cell_size.
  double smoothing = 0.0;
  /// Mirror each point through the symmetry of the primitive nearest to it (cylinder, cone: 180°
  /// about the axis; sphere, box: through the centre).
  bool mirror = true;
  /// Points farther than this from every primitive's surface are kept but not mirrored.
  double max_mirror_distance = 0.01;
  /// Spacing of the samples taken on the primitives' surfaces to fill what neither the view nor
  /// its mirror image covers (the bottom, the silhouette's slits). 0 disables the filling.
  double fill_spacing = 0.003;
  /// A primitive sample is added only when no cloud or mirrored point is closer than this.
  double fill_radius = 0.0045;
  /// Rim bulges: mesh vertices more than max_bulge_inset but less than max_bulge outside every
  /// primitive are moved back to max_bulge_inset outside the nearest (the blended planes
  /// overshoot at a cap's edge by up to the blend radius). max_bulge <= max_bulge_inset: off.
  double max_bulge_inset = 0.002;
  double max_bulge = 0.015;
  /// The reconstructed surface is simplified (model::SimplifyMesh) with every kept vertex within
  /// this distance of the planes of the triangles it replaces: marching tetrahedra make several
  /// small triangles a grid cell, whose number sets the cost of the collision trees, the
  /// pictures and the files. 0 keeps the surface as extracted.
  double simplify_error = 0.0005;
  /// Fewer cloud points than this: no reconstruction, the primitives' tessellation is returned.
  int min_points = 30;
  /// Segments around curved surfaces of the fallback tessellation (model::PrimitivesMesh).
  int fallback_segments = 48;

  /// False (with the field and the bad value in `error`, if not null) unless cell_size,
  /// max_mirror_distance and fill_radius are finite and > 0; smoothing and fill_spacing finite and
  /// >= 0; max_grid_vertices >= 1000; blend_radius finite and >= 0; min_points >= 1;
  /// fallback_segments >= 8; simplify_error finite and >= 0.
  bool IsValid(std::string* error) const;
};

/// What BuildObjectMesh made and how.
struct ObjectMeshResult {
  /// The object's surface in the cloud's frame C (metres): one closed, consistently oriented
  /// surface, counter-clockwise seen from outside (model::AnalyzeTopology(mesh_C).closed() and
  /// model::SignedVolume(mesh_C) > 0), unless `reconstructed` is false: then the primitives'
  /// tessellation (closed per primitive; overlapping primitives overlap), or empty when there are
  /// no primitives either.
  model::TriangleMesh mesh_C;
  /// True when mesh_C was reconstructed from the points; false for the fallback.
  bool reconstructed = false;
  /// Counts of the points the surface was fitted to.
  int cloud_points = 0;     ///< Of the cluster, above the support, with a usable normal.
  int mirrored_points = 0;  ///< Mirror images kept.
  int filled_points = 0;    ///< Samples of the primitives where no point was near.
  /// The grid's cell edge actually used (>= options.cell_size).
  double cell_size = 0.0;
  /// Enclosed volume of mesh_C (m^3), 0 for an empty mesh.
  double volume = 0.0;
  /// One line for people: the counts, the grid, the mesh size, or why the fallback was used.
  std::string message;
};

/// Builds a closed mesh of one object from `cluster_C` (its points p_CQ in metres, frame C, with
/// unit normals facing the sensor; normals are required) and its fitted `primitives_C` (posed in
/// C). The completed point set is: the cloud; each point mirrored through the symmetry of its
/// nearest primitive (when within max_mirror_distance of it), dropped when it lands inside
/// another primitive or below the support; and samples of the primitives' surfaces where no point
/// is within fill_radius (which closes the bottom). The surface is the zero set of a blend of the
/// points' oriented planes (f < 0 inside) on a grid over the completed points' bounds, intersected
/// with the half-space above `support_plane_C` when given ((nhat_C, d), nhat·p + d = 0, d > 0 on
/// the sensor side, |nhat| = 1), extracted by marching tetrahedra (which cannot leave cracks), and
/// the largest connected piece is kept. When the cloud has fewer than min_points points above the
/// support, or the reconstruction is not a closed outward surface, the result falls back to
/// model::PrimitivesMesh of `primitives_C` and says why. Deterministic.
/// Throws std::invalid_argument for invalid options, normals missing or not one per point, or a
/// support plane that is not finite with a unit normal.
ObjectMeshResult BuildObjectMesh(const PointCloud& cluster_C,
                                 const std::vector<model::Primitive>& primitives_C,
                                 const std::optional<Eigen::Vector4d>& support_plane_C,
                                 const ObjectMeshOptions& options = {});

}  // namespace perception
