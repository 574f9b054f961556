#include "planning/planner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "model/parallel_for.h"
#include "planning/friction.h"

namespace planning {

// m/s², the gravity `simulate` applies: an object's weight per kg.
constexpr double kGravity = 9.81;

bool PlannerOptions::IsValid(std::string* error) const {
  if (!generation.IsValid(error) || !tester.IsValid(error)) return false;
  std::ostringstream os;
  if (threads < 1) os << "threads must be >= 1; got " << threads;
  if (!(standoff_margin >= 0) || !std::isfinite(standoff_margin)) {
    os << "standoff_margin must be finite and >= 0; got " << standoff_margin;
  }
  if (!(object_density >= 0) || !std::isfinite(object_density)) {
    os << "object_density must be finite and >= 0; got " << object_density;
  }
  if (error) *error = os.str();
  return os.str().empty();
}

bool WeightKnown(const ObjectPlan& plan) {
  return plan.up_W && std::isfinite(plan.grip) && plan.weight > 0;
}

bool HoldsWeight(const ObjectPlan& plan, const QualityResult& quality) {
  if (!WeightKnown(plan)) return true;
  return quality.force_closure && quality.lift * plan.grip >= kWeightMargin * plan.weight;
}

bool RanksBefore(const GraspResult& a, int index_a, const GraspResult& b, int index_b) {
  if (a.quality.epsilon != b.quality.epsilon) return a.quality.epsilon > b.quality.epsilon;
  if (a.quality.volume != b.quality.volume) return a.quality.volume > b.quality.volume;
  return index_a < index_b;
}

ObjectPlan PlanObject(const std::string& name, const std::vector<model::Primitive>& primitives,
                      const hand::HandModel& hand, GraspScene scene, const PlannerOptions& options,
                      const std::function<void(int, int)>& progress) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("PlannerOptions: " + error);
  const auto t0 = std::chrono::steady_clock::now();
  ObjectPlan plan;
  plan.object = name;
  TesterOptions tester_options = options.tester;
  tester_options.threads = std::max(1, options.threads);
  if (!scene.up_W && options.generation.support) scene.up_W = options.generation.support->nhat_W;
  if (tester_options.compute_lift) plan.up_W = scene.up_W;
  const GraspTester tester(hand, std::move(scene), tester_options);
  GenerationOptions gen = options.generation;
  if (hand.parallel_jaw()) {
    // The two-finger rules; the jaw's full opening is the span of its open preshape.
    gen.jaw_opening = HandSpan(hand);
    gen.standoff = tester.PreshapeReach("open") + options.standoff_margin;
  } else {
    gen.standoff =
        std::max(tester.PreshapeReach("cylindrical"), tester.PreshapeReach("spherical")) +
        options.standoff_margin;
  }
  // The support rules' claw preshapes, where the hand has them (a hand without them gets only the
  // paper's rules).
  const auto& preshapes = hand.preshapes();
  double claw_reach = 0;
  for (const char* claw : {"cylindrical_claw", "spherical_claw"}) {
    if (preshapes.count(claw)) claw_reach = std::max(claw_reach, tester.PreshapeReach(claw));
  }
  gen.support_standoff = std::max(gen.standoff, claw_reach + options.standoff_margin);
  gen.palm_radius = tester.PalmRadius();
  for (const auto& [name, dofs] : preshapes) {
    const auto X_HL = hand::LinkPoses(hand, hand::StateFromDofs(hand, dofs));
    auto& points = gen.preshape_points_H[name];
    for (size_t l = 0; l < X_HL.size(); ++l) {
      for (const auto& v : hand.links()[l].collision_L.vertices) points.push_back(X_HL[l] * v);
    }
  }
  for (size_t k = 0; k < primitives.size(); ++k) {
    gen.siblings.clear();
    for (size_t j = 0; j < primitives.size(); ++j) {
      if (j != k) gen.siblings.push_back(primitives[j]);
    }
    for (auto& c : GenerateGrasps(primitives[k], gen)) {
      if (preshapes.count(c.preshape)) plan.candidates.push_back(std::move(c));
    }
  }
  const int n = static_cast<int>(plan.candidates.size());
  std::vector<GraspResult> results(n);
  std::atomic<int> done{0};
  model::ParallelFor(n, options.threads, [&](int i) {
    results[i] = tester.Test(plan.candidates[i]);
    const int d = ++done;
    if (progress) progress(d, n);
  });

  plan.stats.generated = n;
  plan.stats.tested = n;
  for (Outcome o : {Outcome::kCollisionAtStart, Outcome::kNoContact, Outcome::kBlocked}) {
    plan.stats.discarded[OutcomeName(o)] = 0;
  }
  if (tester.scene().arm) plan.stats.discarded[OutcomeName(Outcome::kUnreachable)] = 0;
  std::vector<int> order;
  for (int i = 0; i < n; ++i) {
    if (results[i].outcome == Outcome::kEvaluated) {
      order.push_back(i);
      ++plan.stats.evaluated;
      if (results[i].quality.force_closure) ++plan.stats.force_closure;
    } else {
      ++plan.stats.discarded[OutcomeName(results[i].outcome)];
    }
  }
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return RanksBefore(results[a], a, results[b], b); });
  double volume = 0;
  for (const auto& p : primitives) volume += model::Volume(p);
  plan.weight = options.object_density * volume * kGravity;
  plan.grip = JawGrip(hand);
  if (options.ranking.weight) {
    std::stable_partition(order.begin(), order.end(),
                          [&](int i) { return HoldsWeight(plan, results[i].quality); });
  }
  if (!primitives.empty()) {
    const Graspability g = AssessGraspability(primitives, HandSpan(hand),
                                              MostFriction(hand, tester.scene().object_material),
                                              options.generation.support);
    plan.graspable = g.graspable;
    plan.reason = g.reason;
  }
  if (plan.graspable) {
    for (int i : order) plan.ranked.push_back(std::move(results[i]));
  }
  plan.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

namespace {

// Force closure of `contacts` as they are (a property that depends on neither the torque reference
// point nor the torque scale).
bool Holds(const std::vector<Contact>& contacts) {
  if (contacts.size() < 2) return false;
  QualityOptions q;
  q.compute_volume = false;
  return HasForceClosure(contacts, q);
}

// Force closure of `contacts` with every friction set to `mu`.
bool HoldsAt(std::vector<Contact> contacts, double mu) {
  for (auto& c : contacts) c.friction = mu;
  return Holds(contacts);
}

// CriticalContacts of contacts known to hold.
int CriticalOfHolding(const std::vector<Contact>& contacts) {
  int critical = 0;
  std::vector<Contact> others(contacts.begin() + 1, contacts.end());
  for (size_t k = 0; k < contacts.size(); ++k) {
    // `others` is `contacts` without contact k.
    if (k > 0) others[k - 1] = contacts[k - 1];
    if (!Holds(others)) ++critical;
  }
  return critical;
}

std::vector<Contact> ContactsOf(const GraspResult& g) {
  std::vector<Contact> out;
  for (const auto& c : g.contacts) out.push_back(c.contact);
  return out;
}

}  // namespace

double HoldingFriction(const std::vector<Contact>& contacts, double mu_max, double tolerance) {
  if (!(mu_max >= 0) || !(tolerance > 0)) {
    throw std::invalid_argument("HoldingFriction: need mu_max >= 0 and tolerance > 0");
  }
  if (!HoldsAt(contacts, mu_max)) return std::numeric_limits<double>::infinity();
  double lo = 0, hi = mu_max;  // fails at lo (or lo = 0), holds at hi
  if (HoldsAt(contacts, 0)) return 0;
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (HoldsAt(contacts, mid) ? hi : lo) = mid;
  }
  return hi;
}

int CriticalContacts(const std::vector<Contact>& contacts) {
  return Holds(contacts) ? CriticalOfHolding(contacts) : 0;
}

void CrossCheckAndRank(const hand::HandModel& hand, GraspScene other, const std::string& checked_on,
                       const PlannerOptions& options, ObjectPlan* plan,
                       std::optional<GraspScene> bare) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("PlannerOptions: " + error);
  if (!plan) throw std::invalid_argument("CrossCheckAndRank: plan must not be null");
  const auto t0 = std::chrono::steady_clock::now();
  TesterOptions tester_options = options.tester;
  tester_options.threads = std::max(1, options.threads);
  tester_options.compute_volume = false;  // the check's epsilon is all the ranking uses
  tester_options.compute_lift = false;
  // When the bare scene is the check's with obstacles left out (as a cloud's plan makes it), a
  // check whose run did not rest on those obstacles is its own bare check (GraspTester::Test).
  std::optional<ObstaclesLeftOut> left_out;
  if (bare) left_out = LeftOut(other, *bare);
  const GraspTester tester(hand, std::move(other), tester_options);
  std::unique_ptr<const GraspTester> bare_tester;
  if (bare) {
    bare_tester = std::make_unique<const GraspTester>(hand, std::move(*bare), tester_options);
  }
  const int n = static_cast<int>(plan->ranked.size());
  std::vector<CrossCheck> checks(n);
  // The most friction any contact could have: the hand's contact links on the grippiest material.
  double mu_cap = 0;
  for (const auto& link : hand.links()) {
    if (!link.can_contact) continue;
    for (const auto& m : KnownMaterials()) {
      mu_cap = std::max(mu_cap, FrictionCoefficient(link.material, m));
    }
  }
  const auto check = [&](int i) {
    const GraspResult& g = plan->ranked[i];
    CrossCheck& c = checks[i];
    bool bare_same = false;
    const GraspResult r =
        left_out ? tester.Test(g.candidate, *left_out, &bare_same) : tester.Test(g.candidate);
    c.tested = true;
    c.outcome = r.outcome;
    c.robust_epsilon = 0;
    if (r.outcome != Outcome::kEvaluated) return;
    c.quality = r.quality;
    c.robust_epsilon = std::min(g.quality.epsilon, c.quality.epsilon);
    const std::vector<Contact> contacts = ContactsOf(r);
    if (r.quality.force_closure && static_cast<int>(contacts.size()) <= kMaxCriticalContacts) {
      c.critical_contacts = CriticalOfHolding(contacts);
    }
    c.clear = !left_out || bare_same;
    c.bare_force_closure = r.quality.force_closure;  // without a bare scene, the check's own
    const bool same = left_out && bare_same && options.tester.shortcuts;
    if (c.bare_force_closure && bare_tester && !same) {
      const GraspResult b = bare_tester->Test(g.candidate);
      c.bare_force_closure = b.outcome == Outcome::kEvaluated && b.quality.force_closure;
    }
    // The friction decides only among grasps whose worse epsilons tie, in practice at 0.
    if (c.robust_epsilon == 0) c.check_friction = HoldingFriction(contacts, mu_cap);
  };
  // The force-closure grasps first; the others only when none of those holds on both models.
  std::vector<int> closed, rest;
  for (int i = 0; i < n; ++i) (plan->ranked[i].quality.force_closure ? closed : rest).push_back(i);
  model::ParallelFor(static_cast<int>(closed.size()), options.threads, [&](int k) {
    checks[closed[k]].holding_friction =
        HoldingFriction(ContactsOf(plan->ranked[closed[k]]), mu_cap);
    check(closed[k]);
  });
  const bool agree = std::any_of(closed.begin(), closed.end(),
                                 [&](int i) { return checks[i].robust_epsilon > 0; });
  model::ParallelFor(static_cast<int>(rest.size()), options.threads, [&](int k) {
    checks[rest[k]].holding_friction = HoldingFriction(ContactsOf(plan->ranked[rest[k]]), mu_cap);
    if (!agree) check(rest[k]);
  });
  std::vector<char> weight_held(n);
  for (int i = 0; i < n; ++i) weight_held[i] = HoldsWeight(*plan, plan->ranked[i].quality);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const CrossCheck& ca = checks[a];
    const CrossCheck& cb = checks[b];
    const RankingKeys& key = options.ranking;
    if (key.check && ca.quality.force_closure != cb.quality.force_closure) {
      return ca.quality.force_closure;
    }
    if (key.weight && weight_held[a] != weight_held[b]) return weight_held[a] > weight_held[b];
    if (key.bare && ca.bare_force_closure != cb.bare_force_closure) return ca.bare_force_closure;
    // Clearance orders only grasps that hold on the check (every other counts as clear).
    if (key.clear && ca.RanksAsClear() != cb.RanksAsClear()) return ca.RanksAsClear();
    if (key.critical && ca.critical_contacts != cb.critical_contacts) {
      return ca.critical_contacts < cb.critical_contacts;
    }
    if (key.epsilon && ca.robust_epsilon != cb.robust_epsilon) {
      return ca.robust_epsilon > cb.robust_epsilon;
    }
    if (key.friction && ca.check_friction != cb.check_friction) {
      return ca.check_friction < cb.check_friction;
    }
    if (key.friction && ca.holding_friction != cb.holding_friction) {
      return ca.holding_friction < cb.holding_friction;
    }
    return a < b;  // the former rank: the plan's weight, epsilon, volume, generation order
  });
  // The leading grasps (up to kShiftedLeaders that hold on the check, bare and clear alike) again
  // on the bare check (the check without a bare scene) from starts kShiftedStart off along the
  // palm's x and y axes: those whose closure survives more of the four shifts first.
  int leaders = 0;
  while (options.ranking.shifted && leaders < std::min(n, kShiftedLeaders) &&
         checks[order[leaders]].quality.force_closure &&
         (!options.ranking.bare ||
          checks[order[leaders]].bare_force_closure == checks[order[0]].bare_force_closure) &&
         (!options.ranking.clear ||
          checks[order[leaders]].RanksAsClear() == checks[order[0]].RanksAsClear()) &&
         (!options.ranking.weight || weight_held[order[leaders]] == weight_held[order[0]])) {
    ++leaders;
  }
  if (leaders > 1) {
    std::vector<char> held(leaders * 4, 0);
    model::ParallelFor(leaders * 4, options.threads, [&](int k) {
      GraspCandidate shifted = plan->ranked[order[k / 4]].candidate;
      const int axis = (k % 4) / 2, sign = k % 2 ? -1 : 1;
      shifted.X_WH_start.translation() +=
          sign * kShiftedStart * shifted.X_WH_start.linear().col(axis);
      const GraspResult r = (bare_tester ? *bare_tester : tester).Test(shifted);
      held[k] = r.outcome == Outcome::kEvaluated && r.quality.force_closure;
    });
    for (int k = 0; k < leaders * 4; ++k) checks[order[k / 4]].shifted_holds += held[k];
    std::stable_sort(order.begin(), order.begin() + leaders, [&](int a, int b) {
      return checks[a].shifted_holds > checks[b].shifted_holds;
    });
  }
  std::vector<GraspResult> ranked;
  plan->checks.clear();
  for (int i : order) {
    ranked.push_back(std::move(plan->ranked[i]));
    plan->checks.push_back(checks[i]);
  }
  plan->ranked = std::move(ranked);
  plan->checked_on = checked_on;
  plan->stats.seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace planning
