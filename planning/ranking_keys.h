#pragma once
/// @file
/// The keys of the robust ranking of a cloud's plans (CrossCheckAndRank, planner.h), each of which
/// can be left out to measure what it earns: the ranking ablation of docs/results.md.

#include <string>

namespace planning {

/// Which of CrossCheckAndRank's keys order the grasps (all by default). A key left out still has
/// its value computed and recorded in grasps.json (the shifted starts excepted: they are not run);
/// it only no longer orders.
struct RankingKeys {
  bool check = true;     ///< "check": force closure on the check (the other model), held first.
  /// "weight": among those, the grasps that hold the object's weight with the jaw's grip
  /// (HoldsWeight) first; also the first key of PlanObject's own order.
  bool weight = true;
  bool bare = true;      ///< "bare": among those, force closure of the bare check, held first.
  /// "clear": among those, the grasps whose check met nothing but its object and the bare scene's
  /// obstacles (CrossCheck::clear) first.
  bool clear = true;
  bool critical = true;  ///< "critical": the check's critical contacts, ascending.
  bool epsilon = true;   ///< "epsilon": the worse of the two epsilons, descending.
  bool friction = true;  ///< "friction": the friction the check's, then the plan's contacts need.
  bool shifted = true;  ///< "shifted": the leading grasps reordered by their shifted starts' holds.
};

/// The keys left out, as `--ranking-without` takes them: a comma-separated list of the names above
/// ("critical,shifted"); "" leaves none out. Throws std::invalid_argument naming an unknown or
/// repeated name and listing the known ones.
RankingKeys RankingKeysWithout(const std::string& without);

}  // namespace planning
