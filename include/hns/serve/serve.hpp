#pragma once
// `hns guide --serve`: the intervention recorder served to web browsers, one
// session per participant, for studies with many people (guide/controls.hpp is
// the input path it shares with the window).
//
// A participant's page (http://HOST:PORT/?token=T&participant=ID) shows what the
// window shows (the selected seeker's map or the full view, the status line) and an
// always-visible legend of the keys and the mouse; each participant has their own
// arenas (guide.seed and their id), their own file OUT/ID.h5 (OUT/ID.h5.partial
// until their timed block ends; a reconnection with the same id continues it) and an
// optional practice block in OUT/ID.practice.h5. The experimenter's page
// (http://HOST:PORT/experimenter?token=E, its own token; the same as JSON at
// /experimenter.json?token=E) lists every participant and where they stand.
#include <functional>
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/policy/episode.hpp"

namespace hns {

struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (printed)
  std::string out_dir;
  int practice = 0;                // practice episodes before the timed block
  double minutes = 0;              // timed block length; 0: guide.episodes episodes
  std::string token;               // empty: a random one
  std::string experimenter_token;  // the experimenter's page; empty: a random one (never `token`)
  // The study's participant ids, each printed with their own link; only they may join.
  // Empty: any id may join (at most max_participants).
  std::vector<std::string> participants;
  int max_participants = 32;
  bool overwrite = false;  // participants' old files are replaced, not continued
  bool quiet = false;      // no line per joining participant (the bench)
};

// Serves until SIGINT/SIGTERM (or request_guide_stop()); every episode in progress
// is then kept, truncated. `bound` runs once the address is bound, before any
// participant is served (the caller makes the output folder then: a refused address
// leaves nothing). Returns the number of participants seen.
int serve_guidance(const Config& cfg, const ServeOptions& options, const DeciderFactory& teammates = {},
                   const std::function<void()>& bound = {});

// `hns bench serve`: input-to-effect latency and frame delivery with `sessions`
// concurrent participants on localhost, printed as key=value lines.
void bench_serve(const Config& cfg, const std::vector<int>& sessions, double seconds);

// Empty when every id is a participant id (1-40 of [A-Za-z0-9_-]), none repeats and
// they fit max_participants; else one line saying what is wrong.
std::string participant_list_problem(const std::vector<std::string>& ids, int max_participants);

// "HOST:PORT" or "PORT" -> (host, port); throws std::invalid_argument.
std::pair<std::string, int> parse_serve_address(const std::string& text);

}  // namespace hns
