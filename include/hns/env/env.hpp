#pragma once
// The arena as a reinforcement-learning environment: what Python's hns.ParallelEnv
// and hns.VecEnv step (and `hns bench env`, their C++ baseline).
//
// One SeekerEnv is one episode at a time of a setting, with every seeker's frame
// stack (the 20-channel uint8 input the policies see) kept up to date after each
// decision step. An action is a waypoint in metres for a seeker, or none to let
// its own heuristic act. Episodes follow `hns collect`'s seeds: the k-th episode
// after reset(seed) is episode k of `hns collect --seed seed` for the setting,
// so with no actions it is that episode, step for step and pixel for pixel.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/policy/episode.hpp"
#include "hns/render/observer.hpp"

namespace hns {

struct EnvStep {
  int captures = 0;  // hiders caught during this decision step
  bool terminated = false;  // every hider caught
  bool truncated = false;   // time limit reached first
};

class SeekerEnv {
 public:
  SeekerEnv(const Config& cfg, Setting setting, uint64_t seed);
  ~SeekerEnv();

  // Starts the next episode; with a seed, episode 0 of that run seed.
  void reset(std::optional<uint64_t> seed = std::nullopt);
  // One decision step: actions[s] is seeker s's waypoint (none: its heuristic).
  EnvStep step(const std::vector<std::optional<Vec2>>& actions);

  const Setting& setting() const { return setting_; }
  const Config& config() const { return cfg_; }
  int seekers() const { return setting_.seekers; }
  bool done() const { return episode_->done(); }
  int episode_index() const { return index_ - 1; }
  uint64_t episode_seed() const;
  const World& world() const { return episode_->world(); }
  const Episode& episode() const { return *episode_; }
  // Bytes of one seeker's stack: frames * 4 * size * size.
  size_t stack_bytes() const { return observer_->stack_bytes(); }
  // Every seeker's stack at the current step, uint8 [S, frames*4, size, size].
  void observe(uint8_t* out) const;
  // The god view of the current step, RGB [size, size, 3], row 0 at +y.
  std::vector<uint8_t> render(int size);

 private:
  void observe_step();
  Config cfg_;
  Setting setting_;
  uint64_t run_seed_ = 0;
  int index_ = 0;  // the next episode's index
  int god_episode_ = -1;  // the episode god_renderer_'s static layer is of
  std::unique_ptr<Episode> episode_;
  std::unique_ptr<TeamObserver> observer_;  // the seekers' maps and stacks
  std::unique_ptr<SceneRenderer> god_renderer_;
};

// n environments of one setting stepped together on worker threads; environment
// i's run seed is derive_seed(seed, i), and a finished episode restarts at once
// (its last state stays readable until then through the step's result).
class VecEnv {
 public:
  VecEnv(const Config& cfg, Setting setting, int n, uint64_t seed, int threads);
  ~VecEnv();
  int size() const { return static_cast<int>(envs_.size()); }
  SeekerEnv& env(int i) { return *envs_[i]; }
  void reset(std::optional<uint64_t> seed = std::nullopt);
  // actions: [n, S, 2] metres, NaN x for "its heuristic"; returns one EnvStep per
  // environment; environments whose episode ended are reset after their final
  // observation was written to `final_obs` ([n, S, stack] or null).
  std::vector<EnvStep> step(const float* actions, uint8_t* obs, uint8_t* final_obs);
  void observe(uint8_t* obs) const;
  int threads() const { return threads_; }

 private:
  template <class F>
  void for_each_env(F&& f);
  std::vector<std::unique_ptr<SeekerEnv>> envs_;
  int threads_ = 1;
};

struct EnvBenchResult {
  int envs = 0, threads = 0;
  long agent_steps = 0;
  double seconds = 0;
  double agent_steps_per_s() const { return seconds > 0 ? agent_steps / seconds : 0; }
};
// Steps a VecEnv of n environments (seed 0) with heuristic actions for `steps`
// decision steps, after 5 untimed ones.
EnvBenchResult bench_env(const Config& cfg, const Setting& setting, int n, int steps, int threads);

}  // namespace hns
