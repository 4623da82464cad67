#include "hns/policy/rollout.hpp"

#include <algorithm>

namespace hns {

std::vector<std::vector<Vec2>> heuristic_rollout(const World& world, const TeamController& team,
                                                 const std::vector<int>& horizons) {
  std::unique_ptr<World> future = world.clone();
  TeamController heuristic = team;
  heuristic.release_all();
  const int every = world.config().time.decision_every;
  std::vector<std::vector<Vec2>> result;
  int stepped = 0;
  for (int h : horizons) {
    // Decision steps up to this horizon, then read every seeker's position.
    for (; stepped < h; ++stepped) heuristic.advance(*future, every);
    std::vector<Vec2> at;
    for (const Agent& a : future->seekers()) at.push_back(a.pose.position);
    result.push_back(std::move(at));
  }
  return result;
}

}  // namespace hns
