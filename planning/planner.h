#pragma once
/// @file
/// The primitive grasp planner: generate candidates from an object's primitives (the paper's
/// rules), test each against the object's mesh and the obstacles, rank by epsilon, then volume.
/// Results are identical whatever the number of threads: each candidate is tested independently,
/// results are stored by candidate index, and ties are broken by that index.

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "model/primitive.h"
#include "planning/grasp_generation.h"
#include "planning/grasp_tester.h"
#include "planning/graspability.h"
#include "planning/ranking_keys.h"

namespace planning {

struct PlannerOptions {
  GenerationOptions
      generation;  ///< `standoff` is replaced by the hand's reach + `standoff_margin`.
  TesterOptions tester;
  double standoff_margin = 0.025;  ///< m beyond the open hand's reach: the start is clear of it.
  int threads = 1;                 ///< >= 1.
  RankingKeys ranking;  ///< The keys CrossCheckAndRank (and PlanObject: weight) order by (all).
  /// kg/m³: the object's density, for its weight (the primitives' volume; HoldsWeight); 500 as
  /// `simulate` assumes; 0: no weight.
  double object_density = 500;
  bool IsValid(std::string* error) const;
};

struct PlanStats {
  int generated = 0;
  int tested = 0;
  int evaluated = 0;
  int force_closure = 0;
  double seconds = 0;
  /// Outcome name -> count (every reason listed, 0 too; "unreachable" only when there is an arm).
  std::map<std::string, int> discarded;
};

/// A grasp's second opinion: its start executed again on another model of the object.
struct CrossCheck {
  /// Force-closure grasps are re-executed; the others too when none of those holds on both
  /// models (CrossCheckAndRank).
  bool tested = false;
  Outcome outcome = Outcome::kNoContact;
  QualityResult quality;  ///< Zero unless `outcome` is kEvaluated.
  /// The worse of the two epsilons (0 when not tested or not evaluated): what the ranking uses.
  double robust_epsilon = 0;
  /// The smallest friction coefficient that, given to every contact of the plan's grasp (on the
  /// model it was planned on), gives force closure, to 0.005; up to the most friction the hand's
  /// contact links have with any material, infinity beyond. Set for every grasp, tested or not:
  /// the ranking's second key, so that when the check rejects every grasp (or the plan has no
  /// force closure) the grasp nearest to holding comes first.
  double holding_friction = std::numeric_limits<double>::infinity();
  /// HoldingFriction of the contacts the check found (on the other model), for a grasp that does
  /// not hold on both (robust_epsilon 0: where it decides); infinity when it holds on both, was not
  /// re-executed or not evaluated there, or no friction up to that most holds.
  double check_friction = std::numeric_limits<double>::infinity();
  /// CriticalContacts of the check's contacts: how many of them the check's force closure cannot
  /// lose (0 without it, and for a closure of more than kMaxCriticalContacts contacts).
  int critical_contacts = 0;
  /// Whether the check still holds with only the obstacles known for certain (CrossCheckAndRank's
  /// `bare` scene: e.g. the table, not the other objects' meshes nor the voxels); false when the
  /// check does not hold; the check's own closure when no bare scene was given.
  bool bare_force_closure = false;
  /// Whether the check's run rested on nothing the bare scene leaves out (GraspTester::Test's
  /// `same_without`): no collision answer of its approach, closing or back-off came from the other
  /// objects' meshes or the voxels, so the hand meets only its object and the table on its way.
  /// True when no bare scene was given or the bare scene is not the check's with obstacles left
  /// out (LeftOut); false when the check was not run.
  bool clear = false;
  /// The ranking's `clear` key: `clear` for a grasp that holds on the check, true for any other.
  bool RanksAsClear() const { return clear || !quality.force_closure; }
  /// For the leading grasps only (CrossCheckAndRank): of the bare check (the check without a bare
  /// scene) re-executed from four starts kShiftedStart off along the palm's x and y axes, how many
  /// hold; 0 for the others.
  int shifted_holds = 0;
};

/// CrossCheckAndRank counts critical contacts only for checks of at most this many contacts; a
/// closure of more is taken to survive the loss of any one. (Each count costs one quality
/// evaluation per contact, and those of a box's flat faces fall back to the full hull: counting
/// them for the 56 closed grasps of the YCB sugar box, ~17 contacts each, took 40 s against 3 s
/// for the rest of its plan. In the sim-to-truth plans, no grasp of more than 12 contacts among
/// each object's best ten had a critical one.)
constexpr int kMaxCriticalContacts = 12;

/// CrossCheckAndRank re-executes the leading grasps (up to this many that hold on the check) from
/// starts this far off (m) along the palm's x and y axes: the error of a hand placed by an arm,
/// and about the fit's rms.
constexpr int kShiftedLeaders = 5;
constexpr double kShiftedStart = 1e-3;

struct ObjectPlan {
  std::string object;
  std::vector<GraspCandidate> candidates;  ///< Every generated start, in generation order.
  /// Evaluated grasps, best first; none when the object is not graspable.
  std::vector<GraspResult> ranked;
  /// AssessGraspability of the object's primitives, with the most friction the hand's contact links
  /// have with its material (MostFriction) and the hand's span (HandSpan): false, with the reason,
  /// for an object this hand cannot hold with these materials (graspability.h).
  bool graspable = true;
  std::string reason;
  /// N: the weight of the primitives' volume at PlannerOptions::object_density, and the hand's
  /// grip (JawGrip; infinity when not known).
  double weight = 0;
  double grip = std::numeric_limits<double>::infinity();
  /// The direction against gravity the grasps' lift is measured along (GraspScene::up_W, or the
  /// support's normal); unset when none is known or the lift is not computed (every lift 0).
  std::optional<Eigen::Vector3d> up_W;
  PlanStats stats;
  /// After CrossCheckAndRank: what the checks ran on, and one check per grasp of `ranked`.
  std::string checked_on;
  std::vector<CrossCheck> checks;
};

/// Plans one object. `primitives` generate the candidates; `scene` holds the mesh they are tested
/// on and the obstacles (its up_W, when unset, is the support's normal). The grasps that hold the
/// object's weight (HoldsWeight) come first, each group ranked by RanksBefore. An object that is
/// not graspable (ObjectPlan::graspable) is still planned (its stats count every candidate), but
/// its `ranked` is left empty: no first grasp that cannot hold. `progress`, if given, is called
/// from worker threads with (done, total).
ObjectPlan PlanObject(const std::string& name, const std::vector<model::Primitive>& primitives,
                      const hand::HandModel& hand, GraspScene scene, const PlannerOptions& options,
                      const std::function<void(int, int)>& progress = nullptr);

/// Robust ranking, for a plan made on an uncertain model of the object (a mesh reconstructed from
/// one view): re-executes every force-closure grasp of `plan` in `other` (another model of the same
/// object, e.g. its fitted primitives, with the same obstacles), and when none of them holds
/// there too (the two models disagree about the object) every other evaluated grasp as well;
/// records the checks under the name `checked_on`, and re-ranks by
/// 1. force closure on the check (true first), then (in either group) the grasps that hold the
///    object's weight (HoldsWeight; true first), then among those that hold on the check, force
///    closure of the check re-executed in `bare` (`other` with only the obstacles known for
///    certain, e.g. the table; true first: a closure that does not rest on the uncertain ones; when
///    no bare scene is given, e.g. `other` has no uncertain obstacles, the check's closure stands
///    for it),
/// 2. the check's critical contacts (CriticalContacts, ascending: a closure that survives the loss
///    of any one contact first; counted for checks of up to kMaxCriticalContacts contacts),
/// 3. the worse of the two epsilons (descending),
/// 4. the friction the check's contacts need (CrossCheck::check_friction, ascending),
/// 5. the friction the plan's contacts need (CrossCheck::holding_friction, ascending),
/// 6. the former rank (the plan's weight, epsilon, volume, generation order);
/// then the leading grasps (up to kShiftedLeaders that hold on the check, all with the first one's
/// bare closure and weight) are re-executed in `bare` (or `other`, without it) from four starts
/// kShiftedStart off along the palm's x and y axes, and ordered by how many of those hold
/// (descending; ties keep the order above). So a grasp that holds on both models comes before one
/// that holds on one only, and when the check rejects every grasp, the one nearest to holding comes
/// first. Each key can be left out (`options.ranking`, RankingKeys): it then no longer orders.
/// Deterministic for any `options.threads`.
void CrossCheckAndRank(const hand::HandModel& hand, GraspScene other, const std::string& checked_on,
                       const PlannerOptions& options, ObjectPlan* plan,
                       std::optional<GraspScene> bare = std::nullopt);

/// The smallest friction coefficient mu in [0, mu_max] such that `contacts` with every friction set
/// to mu have force closure, to within `tolerance` (bisection: force closure only grows with mu);
/// infinity when even mu_max gives none.
double HoldingFriction(const std::vector<Contact>& contacts, double mu_max,
                       double tolerance = 0.005);

/// How many of `contacts` a force closure depends on: the contacts whose removal (each alone, the
/// others kept) leaves no force closure. 0 when `contacts` have none; at most contacts.size().
int CriticalContacts(const std::vector<Contact>& contacts);

/// A grasp holds its object's weight when its lift (QualityResult::lift, along the scene's up)
/// times the hand's grip is at least this many times the weight: `simulate` lifts and shakes at up
/// to 1.32 g, and the plan's model is not the object. Chosen on the physics of seeds 801–820 with
/// the Franka Hand, ranked without the weight: of the force-closure top-1 grasps, all but one that
/// held lift 1.77 times their weight or more, and 6 of the 8 that dropped less than 1.5 times.
constexpr double kWeightMargin = 1.5;

/// Whether a grasp of quality `quality` holds `plan`'s object's weight: force closure and
/// lift × grip ≥ kWeightMargin × weight. True whatever the grasp when the grip (a hand with
/// revolute fingers), the weight (density 0) or the up (no support) is not known: the rule then
/// orders nothing.
bool HoldsWeight(const ObjectPlan& plan, const QualityResult& quality);

/// Whether HoldsWeight can tell: `plan` has an up, a finite grip and a weight above 0.
bool WeightKnown(const ObjectPlan& plan);

/// Epsilon, then volume, descending; ties by generation order (the `index` of each result).
bool RanksBefore(const GraspResult& a, int index_a, const GraspResult& b, int index_b);

}  // namespace planning
