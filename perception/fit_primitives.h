#pragma once
/// @file
/// Stage 5 of perception: shape primitives (sphere, cylinder, cone, box) fitted to one object's
/// points, with finite sizes, chosen by how well each explains the points.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "model/primitive.h"
#include "perception/point_cloud.h"

namespace perception {

/// Settings of FitPrimitives. Lengths in metres, angles in radians, in the cloud's frame C.
struct FitOptions {
  /// A point is an inlier of a surface when its distance to it is below this ...
  double distance_threshold = 0.005;
  /// ... and its normal is within this angle of the surface's normal there (the normals' sign
  /// is taken from the majority, so inward-facing normals of a full 360-degree scan work too).
  double max_normal_angle = 35.0 * 3.14159265358979323846 / 180.0;
  /// Hypothesis generation and least squares use at most this many points of the cluster (an
  /// even stride, deterministic); inliers and scores are computed on every point.
  int max_sample_points = 1500;
  /// RANSAC iterations of each closed-form generator (per shape type).
  int ransac_iterations = 200;
  /// Iterations of PCL's sample-consensus models (SACSegmentationFromNormals; 0 skips them).
  int pcl_iterations = 200;
  /// PCL's normal distance weight for its cylinder and cone (0: distance only; PCL 1.13 mixes
  /// radians with metres through it).
  double pcl_normal_distance_weight = 0.0;
  /// The neighbourhood the cloud's normals were estimated over (CleanOptions::normal_radius, or
  /// the normal_k nearest points when normal_k > 0): a point's normal, a mean over that
  /// neighbourhood, is compared in model selection with the model's normals averaged over the
  /// same neighbours, not with the normal at the point (where the surface curves within the
  /// neighbourhood, near a cone's apex, across a thin cylinder, at a silhouette, the two differ).
  /// normal_radius = 0 and normal_k = 0: the model's normal at the point. FitCloud sets both
  /// from its CleanOptions.
  double normal_radius = 0.015;
  int normal_k = 0;
  /// Least squares leaves out points whose normal is more than this from their view ray (seen
  /// at grazing incidence: at silhouettes, the noisiest, and pushed back by mixed-depth pixels).
  double max_incidence_angle = 70.0 * 3.14159265358979323846 / 180.0;
  /// Levenberg-Marquardt iterations per refinement round, and rounds (each re-selects inliers).
  int lm_iterations = 25;
  int refine_rounds = 3;
  /// Sphere, cylinder and cone (base) radii outside [min_radius, max_radius] are invalid, and so
  /// is any primitive longer than max_extent; so is a sphere or cylinder whose radius exceeds the
  /// diagonal of its points' bounding box (a curved stand-in for a flat patch). A box thinner than
  /// min_radius with its hidden faces bounded is a surface patch: the next best hypothesis wins
  /// (with none, only a body without a support stays the patch).
  double min_radius = 0.004;
  double max_radius = 0.25;
  double max_extent = 0.6;
  /// A cone whose half-angle is below min_cone_half_angle is a cylinder (it cannot be told apart
  /// from one under sensor noise); above max_cone_half_angle it is a disc.
  double min_cone_half_angle = 4.0 * 3.14159265358979323846 / 180.0;
  double max_cone_half_angle = 70.0 * 3.14159265358979323846 / 180.0;
  /// A primitive needs at least min_inliers inliers and this fraction of its points as inliers.
  int min_inliers = 30;
  double min_inlier_fraction = 0.3;
  /// Model selection: score = N ln(mean truncated squared residual) + parameter_penalty * k ln N
  /// (BIC-like; k = 4 sphere, 5 cylinder, 6 cone, 9 box; lower wins).
  double parameter_penalty = 1.0;
  /// Further primitives are fitted to the largest connected leftover part (points no primitive
  /// explains, connected within leftover_cluster_tolerance) while it holds at least
  /// leftover_min_points and leftover_fraction of the cluster, up to max_primitives in all.
  double leftover_fraction = 0.03;
  int leftover_min_points = 30;
  double leftover_cluster_tolerance = 0.01;
  int max_primitives = 3;
  /// A cylinder, cone or box whose axis is within support_snap_angle of the support plane's
  /// normal and whose bottom is within support_snap_distance of the plane stands on it: its
  /// bottom is extended (or trimmed) to the plane.
  double support_snap_angle = 15.0 * 3.14159265358979323846 / 180.0;
  double support_snap_distance = 0.03;
  /// Seed of the closed-form generators' RANSAC (std::mt19937). PCL's models use their fixed seed.
  uint32_t seed = 1;
  /// Threads that refine and score the hypotheses (each on its own; the result does not depend
  /// on the count).
  int threads = 1;

  /// False (with the field and the bad value in `error`, if not null) unless every length and
  /// angle is finite and > 0 (pcl_normal_distance_weight in [0, 1]; normal_radius >= 0 and
  /// normal_k >= 0), min_radius < max_radius,
  /// min_cone_half_angle < max_cone_half_angle < pi/2, counts >= 1 (pcl_iterations >= 0),
  /// fractions in (0, 1], parameter_penalty >= 0 and threads >= 1.
  bool IsValid(std::string* error) const;
};

/// One hypothesis tried for an object's main primitive, after refinement.
struct FitHypothesis {
  /// "sphere", "cylinder", "cone" or "box".
  std::string type;
  /// Where the starting guess came from: "pcl" (PCL's sample-consensus model), "ransac" (the
  /// closed-form generator from normals in RANSAC), "closed_form" (from all points at once),
  /// "normals_box" (box axes from the normals and the support plane), "support_axis" (a
  /// cylinder along the support normal), "end_cone" (a cone behind a flat end),
  /// "lying_end_cone" (a cone lying on the support behind its tilted base, not refined) or
  /// "cylinder_cone" (a cone from the points near the best cylinder, tried after the others).
  std::string source;
  /// False when the refined primitive is degenerate or out of bounds (see `why`).
  bool valid = false;
  /// Inliers (distance and normal test against the finite primitive) over the points fitted.
  double inlier_fraction = 0;
  /// RMS distance of the inliers to the surface (m).
  double rms = 0;
  /// The model-selection score (lower is better); +inf when invalid.
  double score = 0;
  /// Why it won, lost or is invalid.
  std::string why;
};

/// The primitives of one object.
struct FitResult {
  /// In the cloud's frame C (X_WP means X_CP here), finite sizes, `inliers` and `rms` filled.
  /// The first is the main primitive (fitted to the whole cluster); the others were fitted to
  /// leftover parts. Cylinder and box z axes point up (toward the support's side, or, with no
  /// support, with a positive largest component); a cone's +z points from its base to its apex.
  std::vector<model::Primitive> primitives;
  /// Indices into the input cluster of each primitive's inliers, ascending.
  std::vector<std::vector<int>> primitive_inliers;
  /// Every hypothesis tried for the main primitive, in the order tried.
  std::vector<FitHypothesis> hypotheses;
  /// Indices (ascending) of the points that no primitive explains (farther than
  /// 1.5 * distance_threshold outside every primitive).
  std::vector<int> leftover;
  /// One line for people: what was fitted and why, or why nothing was.
  std::string message;
};

/// Fits primitives to `object`: one cluster (points p_CQ in metres with one unit normal each,
/// facing the sensor, e.g. a ClusterResult::objects entry after CleanCloud). `support_plane` is
/// SupportResult::plane, (nhat_C, d) with nhat_C · p + d = 0 and the objects on its positive
/// side, when one was found: it bounds the bottom of standing primitives and gives a box its
/// vertical axis.
///
/// For each of sphere, cylinder, cone and box, starting guesses come from PCL's
/// sample-consensus models and from closed-form generators on the normals (cylinder axis
/// perpendicular to every normal; cone normals at a constant angle to the axis, apex on every
/// tangent plane; sphere normals through the centre), each in RANSAC and on all points. Every
/// guess is refined by Levenberg-Marquardt on the true point-to-surface distance over re-selected
/// inliers, given finite extent from its inliers (and the support), and scored on all points;
/// the lowest score wins, except that, with a support, a box of the object (not of a part) that
/// stands on no face of it wins only by explaining at least 5% more points than the best other
/// hypothesis (a resting box stands on a face). Then the largest leftover part is fitted the same
/// way, and so on.
///
/// Deterministic: identical input and options give identical output. Too few points, points
/// along a line (a scan's row: no shape), or no valid hypothesis is not an error: no
/// primitives, and `message` says why. Throws
/// std::invalid_argument for invalid options, a non-empty cloud without one normal per point, or
/// a support plane that is not finite with a unit normal.
FitResult FitPrimitives(const PointCloud& object,
                        const std::optional<Eigen::Vector4d>& support_plane,
                        const FitOptions& options = {});

}  // namespace perception
