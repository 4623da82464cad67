#pragma once
// `hns guide`: record D_human, with a person in the window or the scripted
// operator, crash-safe and resumable like `hns collect`.
#include <string>

#include "hns/config/config.hpp"

namespace hns {

struct GuideSummary {
  int written = 0, skipped = 0, successes = 0;
  int interventions = 0;
  double human_seconds = 0;
  bool stopped = false;  // the person closed the window or pressed Esc/q
};

// Episodes of cfg.guide.{setting, episodes, seed} in the human-guidance seed stream.
GuideSummary record_guidance(const Config& cfg, const std::string& out, bool resume);

// One line when no display is reachable for the window, empty when one is.
std::string display_problem();

}  // namespace hns
