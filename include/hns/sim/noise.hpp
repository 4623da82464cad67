#pragma once
// The robot domain's noise (sim.noise): a motion-capture pose sensor and noisy,
// sluggish actuation. Both are off by default, and then draw nothing.
//
// Works with: World, which owns one of each, measures every physics step (a 50 Hz
// motion-capture frame) and drives its bodies through Actuation.
#include <cstdint>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/sim/map.hpp"
#include "hns/sim/rng.hpp"

namespace hns {

// Seed tags of the noise streams (under the episode seed; maps use 1, spawns 2).
constexpr uint64_t kPoseNoiseStream = 0x504F5345, kActuationStream = 0x41435455;

// Motion capture: each measurement is the true pose plus Gaussian jitter, or, for a
// dropped frame, the agent's previous measurement held.
class PoseSensor {
 public:
  PoseSensor() : rng_(0) {}
  PoseSensor(const NoiseConfig& cfg, uint64_t episode_seed) : cfg_(cfg), rng_(derive_seed(episode_seed, kPoseNoiseStream)) {}
  // One frame of agent i (agents in a fixed order, each once per frame): its true
  // pose jittered, or its last measurement held. An agent's first frame never drops.
  Pose measure(int i, const Pose& truth);
  // Draws from a new stream from now on (the measurements held stay).
  void reseed(uint64_t seed) { rng_ = Rng(seed); }

 private:
  NoiseConfig cfg_;
  Rng rng_;
  std::vector<Pose> measured_;
  std::vector<uint8_t> seen_;  // whether agent i has a measurement to hold
};

// Actuation: per decision step a speed factor and heading offset per agent; the
// velocity follows its command through a first-order lag.
class Actuation {
 public:
  Actuation() : rng_(0) {}
  Actuation(const NoiseConfig& cfg, uint64_t episode_seed, int agents)
      : cfg_(cfg), rng_(derive_seed(episode_seed, kActuationStream)), speed_(agents, 1.0), heading_(agents, 0.0) {}
  // New errors for the decision step that starts now.
  void new_command();
  // Draws from a new stream from now on (this step's errors stay).
  void reseed(uint64_t seed) { rng_ = Rng(seed); }
  // The velocity agent i moves at for one physics step of dt: from `current` (its
  // body's velocity now) toward speed along heading, with this step's errors.
  Vec2 velocity(int i, double heading, double speed, const Vec2& current, double dt) const;

 private:
  NoiseConfig cfg_;
  Rng rng_;
  std::vector<double> speed_, heading_;
};

}  // namespace hns
