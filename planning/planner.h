#pragma once
/// @file
/// The primitive grasp planner: generate candidates from an object's primitives (the paper's rules),
/// test each against the object's mesh and the obstacles, rank by epsilon, then volume.
/// Results are identical whatever the number of threads: each candidate is tested independently,
/// results are stored by candidate index, and ties are broken by that index.

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "model/primitive.h"
#include "planning/grasp_generation.h"
#include "planning/grasp_tester.h"

namespace planning {

struct PlannerOptions {
  GenerationOptions generation;  ///< `standoff` is replaced by the hand's reach + `standoff_margin`.
  TesterOptions tester;
  double standoff_margin = 0.025;  ///< m beyond the open hand's reach: the start is clear of it.
  int threads = 1;                 ///< >= 1.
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
  bool tested = false;  ///< Only force-closure grasps are re-executed.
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
};

struct ObjectPlan {
  std::string object;
  std::vector<GraspCandidate> candidates;  ///< Every generated start, in generation order.
  std::vector<GraspResult> ranked;         ///< Evaluated grasps, best first.
  PlanStats stats;
  /// After CrossCheckAndRank: what the checks ran on, and one check per grasp of `ranked`.
  std::string checked_on;
  std::vector<CrossCheck> checks;
};

/// Plans one object. `primitives` generate the candidates; `scene` holds the mesh they are tested
/// on and the obstacles. `progress`, if given, is called from worker threads with (done, total).
ObjectPlan PlanObject(const std::string& name, const std::vector<model::Primitive>& primitives,
                      const hand::HandModel& hand, GraspScene scene, const PlannerOptions& options,
                      const std::function<void(int, int)>& progress = nullptr);

/// Robust ranking, for a plan made on an uncertain model of the object (a mesh reconstructed from
/// one view): re-executes every force-closure grasp of `plan` in `other` (another model of the same
/// object, e.g. its fitted primitives, with the same obstacles), records the checks under the name
/// `checked_on`, and re-ranks by the worse of the two epsilons, then (among grasps whose worse
/// epsilon ties, e.g. every grasp failing the check) by the friction each needs to hold on the
/// plan's model (CrossCheck::holding_friction, ascending), then by the former rank (the plan's
/// epsilon, volume, generation order). So a grasp that holds on both models comes before one that holds on
/// one only, and when the check rejects every grasp, the one nearest to holding comes first.
/// Deterministic for any `options.threads`.
void CrossCheckAndRank(const hand::HandModel& hand, GraspScene other, const std::string& checked_on,
                       const PlannerOptions& options, ObjectPlan* plan);

/// The smallest friction coefficient mu in [0, mu_max] such that `contacts` with every friction set
/// to mu have force closure, to within `tolerance` (bisection: force closure only grows with mu);
/// infinity when even mu_max gives none.
double HoldingFriction(const std::vector<Contact>& contacts, double mu_max,
                       double tolerance = 0.005);

/// Epsilon, then volume, descending; ties by generation order (the `index` of each result).
bool RanksBefore(const GraspResult& a, int index_a, const GraspResult& b, int index_b);

}  // namespace planning
