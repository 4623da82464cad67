#pragma once
// The world state of one episode, stepped at the physics rate (50 Hz).
//
// The map (MapLayout) is immutable; the agents' poses, liveness and contacts
// change every step. Controllers (hns/policy) decide desired headings; World
// turns, moves, collides (Box2D) and captures. It knows neither GL nor torch.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/sim/map.hpp"
#include "hns/sim/noise.hpp"
#include "hns/config/setting.hpp"

class b2World;
class b2Body;

namespace hns {

struct Agent {
  Pose pose;
  bool alive = true;
  double caught_at = -1.0;  // s, when a hider was caught
};

// What an agent touched during the last physics step.
struct Contacts {
  bool wall = false;        // a boundary wall
  Vec2 wall_normal{0, 0};   // pointing back into the arena
  bool seeker = false;      // another seeker (seekers only)
};

class World {
 public:
  // A random episode: map and spawns from the episode seed.
  World(const SimConfig& cfg, Setting setting, uint64_t episode_seed);
  // A hand-made scene (tests, replays).
  World(const SimConfig& cfg, MapLayout map, const std::vector<Pose>& seekers, const std::vector<Pose>& hiders);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  // An independent copy of the current state (poses, captures, time), with its
  // own Box2D world: rollouts step it without touching this one. Its noise (sim.noise)
  // draws the same dice as this world's future, or, given `noise_seed`, a stream of
  // its own (a planner that must not foresee the game's dice).
  std::unique_ptr<World> clone() const;
  std::unique_ptr<World> clone(uint64_t noise_seed) const;
  // A clone (with its own noise stream) as one who knows only some hiders sees it:
  // hider h at known[h] (at rest where that is not where it is), or, with none, out
  // of the game (the planner's team view).
  std::unique_ptr<World> clone_known(uint64_t noise_seed, const std::vector<std::optional<Vec2>>& known) const;

  // One physics step; headings are desired yaws (rad), one per agent.
  void step(const std::vector<double>& seeker_headings, const std::vector<double>& hider_headings);

  const SimConfig& config() const { return cfg_; }
  const MapLayout& map() const { return map_; }
  const StaticScene& scene() const { return map_.scene; }
  // The agents as everything outside the physics knows them: with pose noise
  // (sim.noise), their poses are the motion capture's latest measurement, as on
  // the paper's robots, where heuristics, navigator, operator and maps all read
  // motion capture; liveness is always the truth. Without noise: the truth.
  const std::vector<Agent>& seekers() const { return pose_noise_ ? seen_seekers_ : seekers_; }
  const std::vector<Agent>& hiders() const { return pose_noise_ ? seen_hiders_ : hiders_; }
  // The ground truth, whatever the noise.
  const std::vector<Agent>& true_seekers() const { return seekers_; }
  const std::vector<Agent>& true_hiders() const { return hiders_; }
  const Contacts& seeker_contacts(int i) const { return seeker_contacts_[i]; }
  const Contacts& hider_contacts(int i) const { return hider_contacts_[i]; }
  uint64_t seed() const { return seed_; }

  int physics_steps() const { return steps_; }
  double time() const { return steps_ * dt_; }
  double dt() const { return dt_; }
  int hiders_left() const;
  bool all_caught() const { return hiders_left() == 0; }
  bool time_up() const { return steps_ >= max_steps_; }
  bool done() const { return all_caught() || time_up(); }
  double last_capture_time() const;


  // FNV-1a over every agent's pose and liveness: equal states, equal hashes.
  uint64_t state_hash() const;

 private:
  World() = default;
  void build_bodies();
  void move(const std::vector<double>& seeker_headings, const std::vector<double>& hider_headings);
  void collide();
  void capture();
  void sense_contacts();
  void start_noise();
  void measure();

  SimConfig cfg_;
  MapLayout map_;
  uint64_t seed_ = 0;
  double dt_ = 0.02;
  int steps_ = 0;
  int max_steps_ = 0;
  std::vector<Agent> seekers_, hiders_;
  std::vector<Contacts> seeker_contacts_, hider_contacts_;
  std::unique_ptr<b2World> physics_;
  std::vector<b2Body*> seeker_bodies_, hider_bodies_;
  // Read on every accessor call and physics step: cfg_.noise's checks, once.
  bool pose_noise_ = false, actuation_noise_ = false;
  PoseSensor sensor_;     // seekers then hiders, one frame per physics step
  std::vector<Agent> seen_seekers_, seen_hiders_;
  Actuation actuation_;   // seekers then hiders
};

}  // namespace hns
