#include "hns/eval/teachers.hpp"

#include <stdexcept>

#include "hns/policy/rollout.hpp"

namespace hns {

Perturber::Perturber(const CollectConfig& cfg, uint64_t episode_seed, int seekers)
    : cfg_(cfg), rng_(derive_seed(episode_seed, 0x9E27)), steps_left_(seekers, 0), heading_(seekers, 0.0) {}

void Perturber::decide(Episode& episode) {
  const World& world = episode.world();
  for (size_t s = 0; s < steps_left_.size(); ++s) {
    // Every seeker draws every step, so one seeker's choices never shift another's.
    const double start = rng_.uniform(), offset = rng_.uniform(cfg_.perturb_angle_min, cfg_.perturb_angle_max),
                 side = rng_.uniform() < 0.5 ? -1.0 : 1.0;
    const Pose& pose = world.seekers()[s].pose;
    // A finished perturbation hands the seeker back to its heuristic.
    if (steps_left_[s] == 0 && episode.team().slots()[s].kind == ControllerKind::Perturbed)
      episode.team().release(static_cast<int>(s));
    const bool free = episode.team().slots()[s].kind == ControllerKind::Own;
    if (steps_left_[s] == 0 && free && start < cfg_.perturb_prob) {
      steps_left_[s] = cfg_.perturb_steps;
      heading_[s] = wrap_angle(pose.yaw + side * deg2rad(offset));
    }
    if (steps_left_[s] == 0) continue;
    // A target one navigator ray ahead keeps the seeker going that way, around obstacles.
    const Vec2 target = pose.position + unit(heading_[s]) * world.config().navigator.ray_range;
    episode.team().command(world, static_cast<int>(s), target, ControllerKind::Perturbed);
    --steps_left_[s];
  }
}

DeciderFactory perturber_factory(const CollectConfig& cfg) {
  if (cfg.perturb_prob <= 0) return {};
  return [cfg](Episode& episode) -> std::unique_ptr<Decider> {
    return std::make_unique<Perturber>(cfg, episode.world().seed(), static_cast<int>(episode.world().seekers().size()));
  };
}

void RolloutOracle::decide(Episode& episode) {
  const auto future = heuristic_rollout(episode.world(), episode.team(), {horizon_});
  for (size_t s = 0; s < future[0].size(); ++s)
    episode.team().command(episode.world(), static_cast<int>(s), future[0][s], ControllerKind::Learned);
}

DeciderFactory oracle_factory(const std::string& spec) {
  const std::string prefix = "rollout:";
  if (spec.rfind(prefix, 0) != 0 || spec.size() == prefix.size() ||
      spec.find_first_not_of("0123456789", prefix.size()) != std::string::npos)
    throw std::invalid_argument("--oracle '" + spec + "': expected rollout:K (K decision steps ahead)");
  const int horizon = std::stoi(spec.substr(prefix.size()));
  if (horizon < 1 || horizon > 100) throw std::invalid_argument("--oracle '" + spec + "': K must be 1..100");
  return [horizon](Episode&) -> std::unique_ptr<Decider> { return std::make_unique<RolloutOracle>(horizon); };
}

}  // namespace hns
