#pragma once
// Who drives each seeker of a team: its own heuristic, or a batched seeker policy.
//
// A seeker policy maps the observation stacks of n seekers to n waypoints in one
// call (a learned network runs them as one batch). The learning module implements
// it; the episode runner (eval/runner.hpp) only calls predict(), so nothing below
// learn/ knows LibTorch.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hns/sim/geometry.hpp"
#include "hns/config/setting.hpp"

namespace hns {

class SeekerPolicy {
 public:
  virtual ~SeekerPolicy() = default;
  // n stacks (uint8 [n, frames*4, size, size], FrameHistory::stack) of seekers now
  // at `positions` -> n world positions to drive them to.
  virtual std::vector<Vec2> predict(const uint8_t* stacks, const std::vector<Vec2>& positions) = 0;
};

// A team: per seeker, the policy that drives it (nullptr: its own heuristic).
// A named policy of a team: its label and the run folder or checkpoint as given
// ("heuristic" for the seekers' own), as the eval JSON lists it.
struct TeamMember {
  std::string name, run;
  bool operator==(const TeamMember&) const = default;
};

struct TeamSpec {
  std::string label = "heuristic";  // e.g. "il-long+pe-t", as the eval JSON names it
  std::string team = "single";      // "single" or the k+m split, e.g. "2+1"
  std::vector<std::shared_ptr<SeekerPolicy>> per_seeker;
  std::vector<TeamMember> members;  // each group's policy, in team order

  bool learned() const {
    for (const auto& p : per_seeker)
      if (p) return true;
    return false;
  }
};

// Every seeker its own heuristic.
TeamSpec heuristic_team(const Setting& setting, const std::string& label = "heuristic");

// Loads the policy a run folder or checkpoint names (the learning module's loader).
using PolicyLoader = std::function<std::shared_ptr<SeekerPolicy>(const std::string& run)>;

// --policy and --team for a setting: "heuristic", "RUN", or "name=RUN,name=RUN"
// (heuristic in place of a RUN keeps those seekers' own) split by `team` ("k+m").
// Each named RUN is loaded through `load`. Throws std::invalid_argument
// naming what does not fit.
TeamSpec parse_team(const std::string& policy, const std::string& team, const Setting& setting,
                    const PolicyLoader& load);

}  // namespace hns
