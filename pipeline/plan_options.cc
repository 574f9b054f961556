#include "pipeline/plan_options.h"

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace pipeline {

hand::HandModel LoadHand(const std::string& dir, const std::string& link_material) {
  hand::HandModel hand = hand::HandModel::Load(hand::ResolveHandDir(dir));
  if (!link_material.empty()) hand.SetLinkMaterial(link_material);
  return hand;
}

planning::PlannerOptions MakePlannerOptions(const PlanOptions& s) {
  planning::PlannerOptions options;
  options.generation.density = planning::ParseDensity(s.density);
  if (s.parallel_planes) options.generation.parallel_planes = s.parallel_planes;
  if (s.divisions) options.generation.divisions = s.divisions;
  if (s.rotations) options.generation.rotations = s.rotations;
  if (s.flips) options.generation.flips = s.flips;
  options.tester.compute_volume = s.volume;
  options.tester.compute_lift = s.volume;  // both need the whole hull: --no-volume skips it
  options.object_density = s.object_density;
  options.threads = s.threads > 0 ? s.threads : std::max(1u, std::thread::hardware_concurrency());
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  return options;
}

}  // namespace pipeline
