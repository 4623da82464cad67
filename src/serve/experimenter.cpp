#include "experimenter.hpp"

#include <cmath>

namespace hns::serve {

const char* experimenter_html();

namespace {
using Json = nlohmann::json;

// A figure for the page: rounded to a tenth (ms and s figures need no more).
double tenth(double v) { return std::round(v * 10) / 10; }

Json targets_json(const StudyTargets& t) {
  return Json{{"practice", t.practice},
              {"episodes", t.minutes > 0 ? Json(nullptr) : Json(t.episodes)},
              {"minutes", t.minutes > 0 ? Json(t.minutes) : Json(nullptr)}};
}

// A participant without a session yet: listed, never connected to this server.
Json absent_json(const ParticipantRow& row) {
  return Json{{"id", row.id},
              {"listed", row.listed},
              {"joined", false},
              {"connected", false},
              {"phase", nullptr},
              {"practice_episodes", nullptr},
              {"episodes", nullptr},
              {"minutes", nullptr},
              {"last_input_s", nullptr},
              {"steps", 0},
              {"late_steps", 0},
              {"last_late_ms", nullptr},
              {"max_late_ms", nullptr}};
}

Json session_json(const ParticipantRow& row, const SessionStatus& s) {
  Json j{{"id", row.id},
         {"listed", row.listed},
         {"joined", true},
         {"connected", row.connected},
         {"phase", s.phase},
         {"practice_episodes", s.practice_episodes},
         {"episodes", s.episodes},
         {"minutes", std::round(s.minutes * 100) / 100},
         {"last_input_s", s.input_age_s < 0 ? Json(nullptr) : Json(tenth(s.input_age_s))},
         {"steps", s.stats.steps},
         {"late_steps", s.stats.late_steps},
         {"last_late_ms", s.stats.steps ? Json(tenth(s.stats.last_late_ms)) : Json(nullptr)},
         {"max_late_ms", s.stats.steps ? Json(tenth(s.stats.max_late_ms)) : Json(nullptr)}};
  if (!s.stats.failure.empty()) j["failure"] = s.stats.failure;
  return j;
}
}  // namespace

Json experimenter_status(const StudyTargets& targets, const std::vector<ParticipantRow>& rows) {
  Json list = Json::array();
  int connected = 0, done = 0;
  for (const ParticipantRow& row : rows) {
    list.push_back(row.session ? session_json(row, *row.session) : absent_json(row));
    connected += row.connected;
    done += row.session && row.session->phase == "done";
  }
  const Json counts{{"participants", rows.size()}, {"connected", connected}, {"done", done}};
  return Json{{"targets", targets_json(targets)}, {"counts", counts}, {"participants", list}};
}

std::string experimenter_page() { return experimenter_html(); }

}  // namespace hns::serve
