#pragma once
// `hns guide`: record D_human, with a person in the window or the scripted
// operator, crash-safe and resumable like `hns collect`.
#include <memory>
#include <string>

#include "hns/config/config.hpp"
#include "hns/eval/evaluate.hpp"

namespace hns {

struct GuideSummary {
  int written = 0, skipped = 0, successes = 0;
  int interventions = 0;
  double human_seconds = 0;
  bool stopped = false;  // the person closed the window or pressed Esc/q, or a signal came
};

// Asks a running record_guidance to stop as if the person pressed q: the episode in
// progress is kept as a truncated one. SIGINT and SIGTERM call it while a session runs.
void request_guide_stop();
bool guide_stop_requested();

// While one lives, SIGINT and SIGTERM call request_guide_stop (the flag starts clear).
class GuideStopSignals {
 public:
  GuideStopSignals();
  ~GuideStopSignals();

 private:
  struct Saved;
  std::unique_ptr<Saved> saved_;
};

// Episodes of cfg.guide.{setting, episodes, seed} in the human-guidance seed stream.
// `teammates` (may be empty) makes the decider that drives the seekers the
// operator does not control (a learned policy); empty: their heuristic.
// `replay` (a D_human file of a person's sessions): its episodes instead, each
// person's keys and clicks replayed at the decision steps they acted at.
GuideSummary record_guidance(const Config& cfg, const std::string& out, bool resume,
                             const DeciderFactory& teammates = {}, const std::string& replay = "");

// A finished guided episode's bookkeeping: interventions, seconds under human control
// and the session's length at its time scale (no wall clock).
void add_guidance_stats(EpisodeRecord& record, int interventions, double time_scale, double dt_decision);

// One line when no display is reachable for the window, empty when one is.
std::string display_problem();

}  // namespace hns
