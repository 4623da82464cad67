#pragma once
// The agents' poses at one decision step, from a live world or a recorded episode:
// what the renderer draws and the observers see.
#include <cstdint>
#include <vector>

#include "hns/sim/trajectory.hpp"
#include "hns/sim/world.hpp"

namespace hns {

// Poses at one decision step, in the float precision datasets store, so live
// runs and replays draw exactly the same frames.
struct StepState {
  std::vector<Pose> seekers;
  std::vector<Pose> hiders;
  std::vector<uint8_t> hider_alive;
};
// Step t of a recorded episode.
StepState state_at(const EpisodeRecord& record, int t);
// A live world now, rounded through float as datasets store it.
StepState state_of(const World& world);

}  // namespace hns
