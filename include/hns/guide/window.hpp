#pragma once
// The real-time intervention window (OpenCV highgui).
//
// Shows the selected seeker's own map scaled up (f toggles the full view), a
// status line (time left, hiders left, selected seeker, human control), and
// takes the operator's input: number keys select a seeker, Tab the next one,
// left click sends the selected seeker to that point, right click hands it back
// and selects the next, space pauses, Esc or q stops after saving every finished
// episode.
#include "hns/config/config.hpp"
#include "hns/eval/evaluate.hpp"
#include "hns/guide/session.hpp"

namespace hns {

class GuideWindow {
 public:
  GuideWindow(const Config& cfg, const std::string& title);
  ~GuideWindow();
  // Runs one episode in real time; `teammates` (may be null) drives the seekers
  // the operator does not control. Returns false when the operator quit (the
  // episode is then unfinished and not saved).
  bool run_episode(Episode& episode, GuideSession& session, Decider* teammates = nullptr);
  // The keys and clicks of the episode just run (EpisodeRecord::operator_inputs).
  std::vector<int32_t> take_inputs();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hns
