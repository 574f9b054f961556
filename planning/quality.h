#pragma once
/// @file
/// Grasp quality after Ferrari and Canny: friction cones, the grasp wrench
/// space (GWS) and its epsilon and volume measures. The full definition, its
/// conventions and the fast algorithm are in docs/quality.md. In short:
/// - A contact i has a point p_i (m, world frame W), a unit normal n_i of the
///   object's surface pointing INTO the object, and friction mu_i.
/// - Its Coulomb cone is approximated by m edge forces
///   f_ij = n_i + mu_i (cos th_j t1_i + sin th_j t2_i), th_j = 2 pi j / m,
///   t1_i = unit(n_i x a) with a the world axis (x, y, z; the first on ties)
///   of smallest |n_i . a|, and t2_i = n_i x t1_i (FrictionTangents()).
/// - Wrenches w_ij = [f_ij ; (p_i - c) x f_ij / rho], c the torque reference
///   point (the object's centre of mass), rho the torque scale (m) that makes
///   torque commensurate with force.
/// - The GWS is the convex hull of all w_ij. Force closure: the origin lies
///   strictly inside it (farther than 1e-12 times the largest |w_ij| from its
///   boundary). epsilon = the distance from the origin to the nearest facet;
///   volume = the hull's 6-D volume; both are 0 without force closure. The
///   weakest wrench direction is the nearest facet's unit outward normal: the
///   grasp resists every disturbance wrench of norm <= epsilon, and along that
///   direction no more.
/// - Contact reduction (ReduceContacts()): contacts of one link with the same
///   friction on one flat patch (normal, tangents and plane equal within
///   1e-12) give wrenches that are linear in the contact point, so only the
///   corners of the patch's 2-D convex hull are kept: the GWS, epsilon and
///   volume are unchanged (docs/quality.md).
///
/// Degenerate input never throws: fewer than 2 contacts, a NaN or zero normal,
/// a non-finite or negative friction, wrenches confined to a subspace, or a
/// qhull failure give force_closure = false, epsilon = 0 and a `reason`. Only
/// invalid QualityOptions throw.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace planning {

/// A wrench [force (N); torque / rho (N)], expressed in W.
using Wrench = Eigen::Matrix<double, 6, 1>;

/// A point contact with Coulomb friction, in the world frame W.
struct Contact {
  /// Contact point (m).
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  /// Unit surface normal pointing INTO the object (normalised if not unit).
  Eigen::Vector3d nhat_W{Eigen::Vector3d::UnitZ()};
  /// Coulomb coefficient mu >= 0.
  double friction{0.0};
  /// The hand link that makes the contact (any id, -1 when unknown): only
  /// contacts of one link are reduced together (ReduceContacts()).
  int link{-1};
  /// "Contact(p=[..], n=[..], mu=..)" with enough digits to paste into a test.
  std::string ToString() const;
};

/// How EvaluateQuality() builds and measures the grasp wrench space.
struct QualityOptions {
  /// Friction-cone edges per contact (m); must be in [3, 1024].
  int edges = 8;
  /// Torque reference point c in W (m): the object's centre of mass. Default:
  /// the mean of the contact points (a planner should pass the object's centre
  /// of mass).
  std::optional<Eigen::Vector3d> center;
  /// Torque scale rho (m), finite and > 0. Default: the largest distance from c
  /// to a contact point (a planner should pass the largest distance from c to
  /// the object's surface).
  std::optional<double> torque_scale;
  /// Compute the 6-D volume: the whole hull, the expensive part of the fast
  /// path (~3 ms for 7 contacts against ~0.1 ms for epsilon).
  bool compute_volume = true;
  /// Keep only the corners of each flat patch's contacts (ReduceContacts())
  /// before building the wrenches; the measures are the same either way
  /// (within round-off), the hull much smaller for contacts lying flat on a
  /// face. EvaluateQualityReference() never reduces.
  bool reduce_contacts = true;
  /// A force direction in W (normalised; e.g. against gravity): asks for QualityResult::lift,
  /// which needs the whole hull as the volume does. Unset: lift is 0.
  std::optional<Eigen::Vector3d> lift_direction;
  /// True when every field is valid; otherwise false with the reason in *error
  /// (if not null).
  bool IsValid(std::string* error) const;
};

/// The measures of one grasp, and how they were obtained.
struct QualityResult {
  bool force_closure = false;
  /// Distance from the origin to the nearest facet of the GWS; 0 without force
  /// closure.
  double epsilon = 0.0;
  /// 6-D volume of the GWS; 0 without force closure or when not asked for.
  double volume = 0.0;
  /// Unit outward normal of the nearest facet (force part, torque / rho part);
  /// zero without force closure.
  Wrench weakest = Wrench::Zero();
  /// The largest force along QualityOptions::lift_direction u that the contacts apply with no
  /// torque about c, per newton of their total normal force: max s with [s u; 0] in the GWS,
  /// whose points are the wrenches of contact forces within the (polyhedral) cones whose normal
  /// components sum to 1 N. With u against gravity and c the centre of mass, a grip of G newtons
  /// holds a weight of at most G * lift. 0 without force closure, when not asked for, and in the
  /// rare case that both the completed hull and qhull fail (`method` says so).
  double lift = 0;
  /// Why there is no force closure (empty when there is).
  std::string reason;
  /// How the result was computed, e.g. "fast: expanding polytope, 18 of 56
  /// wrenches, 523 facets".
  std::string method;
  /// Indices (ascending) of the contacts whose friction cones built the GWS:
  /// after the reduction and the merging of coincident contacts (fast path),
  /// every contact (reference); empty when the input check or the frame fails.
  std::vector<int> wrench_contacts;
  /// Multi-line summary with enough digits to paste into a test.
  std::string ToString() const;
};

/// The tangents t1, t2 of the friction cone at a contact with unit normal
/// `nhat` (see the file comment): t1 = unit(nhat x a) for the world axis a of
/// smallest |nhat . a| (x before y before z on ties), t2 = nhat x t1. `nhat`
/// must be unit length.
void FrictionTangents(const Eigen::Vector3d& nhat, Eigen::Vector3d* t1,
                      Eigen::Vector3d* t2);

/// The m = `edges` wrenches of each contact, contact by contact and edge by
/// edge (normals are normalised first). Throws std::invalid_argument for a
/// contact with a non-finite or zero normal, a non-finite position, a negative
/// or non-finite friction, for edges < 1 or for a non-finite c or a rho that is
/// not finite and > 0.
std::vector<Wrench> GraspWrenches(const std::vector<Contact>& contacts,
                                  int edges, const Eigen::Vector3d& center,
                                  double torque_scale);

/// The contacts that carry the grasp wrench space, as indices (ascending) into
/// `contacts`: those of one `link`, with the same friction (exactly), whose
/// normals and friction tangents (FrictionTangents()) agree within 1e-12 and
/// whose points lie in one plane normal to them (within 1e-12 `torque_scale`)
/// form a patch; of a patch of 3 or more contacts only the corners of the
/// points' 2-D convex hull in that plane are kept (points inside it or on its
/// edges are convex combinations of the corners, and so are their wrenches,
/// edge by edge). Patches are formed in input order, each contact joining the
/// first patch it matches. Contacts must be finite with non-zero normals;
/// `torque_scale` must be > 0.
std::vector<int> ReduceContacts(const std::vector<Contact>& contacts,
                                double torque_scale);

/// Epsilon and volume of the grasp, fast (~0.1 ms for 7 contacts x 8 edges):
/// the contacts are reduced to their patches' corners (ReduceContacts(), unless
/// `options.reduce_contacts` is false; the torque reference point and scale
/// defaults come from all of them), contacts that coincide are merged, force
/// closure is decided first by a
/// minimum-norm-point search (no hull), and epsilon comes from an expanding
/// polytope that builds only the part of the hull near the origin; it equals
/// the exact hull's value to within 1e-13 (docs/quality.md). The volume, if
/// asked for, completes that polytope to the whole hull (~3 ms; qhull if
/// round-off defeats it). Should the polytope's bookkeeping ever fail, the
/// reference is used and `method` says so. Thread-safe (scratch storage is
/// per thread). Throws std::invalid_argument only for invalid `options`.
QualityResult EvaluateQuality(const std::vector<Contact>& contacts,
                              const QualityOptions& options);

/// EvaluateQuality(contacts, options).force_closure, without the measures and
/// without making any text: the planner's friction search and critical-contact
/// counts ask only this. The expanding polytope stops as soon as its nearest
/// facet is farther than 1e-9 times the largest wrench norm from the origin
/// (the inner polytope then proves closure); otherwise every step, and the
/// qhull fallback, is EvaluateQuality()'s. The answers differ only when
/// EvaluateQuality()'s polytope proves closure, fails later, and its qhull
/// fallback says "no closure": this says "closure" (docs/quality.md).
/// `options.compute_volume` matters only where EvaluateQuality()'s does: in
/// the fallback. Throws std::invalid_argument only for invalid `options`.
bool HasForceClosure(const std::vector<Contact>& contacts,
                     const QualityOptions& options);

/// The same measures from the plain qhull hull of all wrenches (the reference;
/// ~15 ms for 7 contacts x 8 edges). Throws std::invalid_argument only for
/// invalid `options`.
QualityResult EvaluateQualityReference(const std::vector<Contact>& contacts,
                                       const QualityOptions& options);

namespace internal {

/// std::abs(A.determinant()) bit for bit as Eigen 3.4 computes it for a 6x6
/// (an unblocked partial-pivot LU: the first largest |pivot| in the column,
/// division by it, the rank-1 update, then the diagonal's product paired as
/// (d0 (d1 d2)) (d3 (d4 d5)), as Eigen's unrolled reduction does; the
/// permutation's sign drops out), at a third of the cost: the volume sums one
/// per facet. Exposed for its test.
double AbsDeterminant(const Eigen::Matrix<double, 6, 6>& A);

}  // namespace internal

}  // namespace planning
