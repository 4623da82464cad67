#pragma once
// The experimenter's page of `hns guide --serve`: every participant of the study and
// where they stand (connected, phase, episodes and minutes against the targets, their
// last input, how late their decision steps run), as JSON for scripts and as a page
// that polls it. GuideServer gathers the rows; this file only shapes them.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "participant.hpp"

namespace hns::serve {

// What every participant is measured against.
struct StudyTargets {
  int practice = 0;    // practice episodes
  int episodes = 0;    // timed-block episodes (when minutes is 0)
  double minutes = 0;  // timed-block minutes of play; 0: the episodes count
};

// One participant: listed (--participants) or joined, and their session once they have one.
struct ParticipantRow {
  std::string id;
  bool listed = false;
  bool connected = false;
  std::optional<SessionStatus> session;  // none before their first connection
};

// {"targets": {...}, "participants": [{"id", "connected", "phase", "episodes", ...}], "counts": {...}}
nlohmann::json experimenter_status(const StudyTargets& targets, const std::vector<ParticipantRow>& rows);

// The page (it fetches /experimenter.json with its own token every second).
std::string experimenter_page();

}  // namespace hns::serve
