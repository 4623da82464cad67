#pragma once
// What the learning tests share: a scratch folder of this process and a hand-made episode.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "../scratch.hpp"
#include "hns/sim/trajectory.hpp"

namespace hns {

inline std::string scratch(const std::string& name) {
  return (test_scratch_folder("hns_learn_") / name).string();
}

// 3 seekers moving along x at known speeds: seeker s is at x = s * 10 + t * (s + 1).
inline EpisodeRecord hand_made_episode(int steps) {
  EpisodeRecord r;
  r.setting = {3, 1};
  r.num_steps = steps;
  for (int t = 0; t <= steps; ++t) {
    for (int s = 0; s < 3; ++s)
      for (float v : {float(s * 10 + t * (s + 1)), float(-s), 0.f}) r.seekers_pose.push_back(v);
    for (float v : {20.f, 20.f, 0.f}) r.hiders_pose.push_back(v);
    r.hiders_alive.push_back(1);
  }
  r.controller.assign(static_cast<size_t>(steps) * 3, 0);
  r.waypoint.assign(static_cast<size_t>(steps) * 6, std::nanf(""));
  return r;
}

}  // namespace hns
