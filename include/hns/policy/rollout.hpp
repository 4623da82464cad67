#pragma once
// What the heuristic team would do from here: a rollout of a cloned world.
//
// Works with World::clone and a copy of the TeamController (so every seeker's
// heuristic memory and every hider's held choice carry over). Used to label the
// states a learned policy visits (dataset aggregation) and as an oracle that proves
// the learned-control path (hns eval --oracle rollout:K).
#include <vector>

#include "hns/policy/team.hpp"

namespace hns {

// Every seeker's position after each of `horizons` decision steps (ascending) of
// the heuristic team from the current state: result[k][s]. Past the episode's end
// (all caught or time up) positions stay where the episode ended.
std::vector<std::vector<Vec2>> heuristic_rollout(const World& world, const TeamController& team,
                                                 const std::vector<int>& horizons);

}  // namespace hns
