#pragma once
// One episode, stepped decision step by decision step, with its recording.
//
// A decision step (0.2 s) is: record the state, let a decider (learned policy,
// human, scripted operator) give seekers waypoints, record the controls, then run
// its physics steps: decide headings, move, collide, capture.
#include <functional>
#include <memory>

#include "hns/policy/collaboration.hpp"
#include "hns/policy/team.hpp"
#include "hns/sim/trajectory.hpp"
#include "hns/sim/world.hpp"

namespace hns {

class Episode {
 public:
  Episode(const SimConfig& cfg, Setting setting, uint64_t seed, int index = 0);
  // A hand-made scene (tests).
  Episode(const SimConfig& cfg, MapLayout map, const std::vector<Pose>& seekers, const std::vector<Pose>& hiders);

  bool done() const { return world_->done(); }
  int decision_step() const { return decision_step_; }
  World& world() { return *world_; }
  const World& world() const { return *world_; }
  TeamController& team() { return *team_; }
  const TeamController& team() const { return *team_; }

  // From now on, every decision step is also labelled with the heuristic team's
  // rollout positions of all seekers after `horizons` decision steps
  // (EpisodeRecord::rollout; dataset aggregation and rollout-labelled collects).
  void label_rollouts(std::vector<int> horizons);

  // Records the state at the start of this decision step (call before deciding).
  void begin_decision_step();
  // Records the controls just decided and runs this step's physics steps.
  void run_decision_step();
  // Convenience: begin + run.
  void step() {
    begin_decision_step();
    run_decision_step();
  }
  // Records the final state and returns the whole record.
  EpisodeRecord finish();

 private:
  void record_state();
  void record_rollout();
  std::unique_ptr<World> world_;
  std::unique_ptr<TeamController> team_;
  EpisodeRecord record_;
  CollaborationMeter meter_;  // fed every recorded state; its figures go into the record
  int decision_step_ = 0;
  bool state_recorded_ = false;
};

// Gives seekers waypoints at each decision step (a learned policy, an operator).
class Decider {
 public:
  virtual ~Decider() = default;
  virtual void decide(Episode& episode) = 0;
};
// Makes the decider of one episode (nullptr: the heuristic team alone).
using DeciderFactory = std::function<std::unique_ptr<Decider>(Episode&)>;

// Plays an episode to the end, the decider (if any) acting at every decision step.
// `stop`, when given, is asked before each decision step: once it says yes the episode
// ends where it is, its record marked truncated.
EpisodeRecord play(Episode& episode, Decider* decider = nullptr, const std::function<bool()>& stop = {});

// Runs a heuristic-team episode to the end.
EpisodeRecord run_heuristic_episode(const SimConfig& cfg, Setting setting, uint64_t seed, int index = 0);

}  // namespace hns
