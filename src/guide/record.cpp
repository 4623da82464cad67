#include "hns/guide/record.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>

#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"
#include "hns/eval/runner.hpp"
#include "hns/guide/operator.hpp"
#include "hns/guide/window.hpp"
#include "hns/util/progress.hpp"

namespace hns {

std::string display_problem() {
  const char* x = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((x && *x) || (wayland && *wayland)) return "";
  return "no display for the guide window: run under a display (e.g. xvfb-run hns guide ...) or use --operator planner "
         "or scripted";
}

namespace {

std::atomic<bool> stop_flag{false};
extern "C" void on_stop_signal(int) { stop_flag.store(true); }

// SIGINT/SIGTERM stop the session like q while it runs; the old handlers come back after.
struct StopSignals {
  struct sigaction old_int {
  }, old_term{};
  StopSignals() {
    stop_flag.store(false);
    struct sigaction a {};
    a.sa_handler = on_stop_signal;
    sigemptyset(&a.sa_mask);
    sigaction(SIGINT, &a, &old_int);
    sigaction(SIGTERM, &a, &old_term);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

// Guidance bookkeeping of a finished episode.
void add_guidance(EpisodeRecord& r, int interventions, double time_scale, double dt_decision) {
  r.interventions = interventions;
  size_t human_steps = 0;
  for (int t = 0; t < r.num_steps; ++t) {
    bool any = false;
    for (int s = 0; s < r.seekers(); ++s) any |= r.controller_at(t, s) == 1;
    human_steps += any ? 1 : 0;
  }
  r.human_seconds = human_steps * dt_decision;
  // The session's length at its time scale (for a headless operator: the length a
  // real-time session would take; no wall clock enters the data).
  r.wall_minutes = r.num_steps * dt_decision / time_scale / 60.0;
}

}  // namespace

void request_guide_stop() { stop_flag.store(true); }
bool guide_stop_requested() { return stop_flag.load(); }

namespace {

// A headless operator (and the guided team's learned teammates, if any) at each
// decision step; it keeps its session's intervention count in `interventions`.
class GuidedDecider : public Decider {
 public:
  GuidedDecider(Episode& episode, const GuideConfig& cfg, std::unique_ptr<Decider> mates, int& interventions)
      : op_(make_operator(episode, cfg)), mates_(std::move(mates)), interventions_(interventions) {}
  void decide(Episode& episode) override {
    op_->decide(episode);
    if (mates_) mates_->decide(episode);
    interventions_ = op_->session().interventions();
  }

 private:
  std::unique_ptr<Operator> op_;
  std::unique_ptr<Decider> mates_;
  int& interventions_;
};

// The session's bookkeeping: a finished (or, once, a stopped) episode is written; after
// a stop nothing more is (a stop keeps the episode in progress, truncated, and nothing
// if not one step of it ran).
struct SessionWriter {
  DatasetWriter& writer;
  GuideSummary& summary;
  Progress& progress;
  double time_scale, dt_decision;
  bool add(EpisodeRecord& record, int interventions) {
    if (summary.stopped) return false;
    summary.stopped = record.truncated;
    if (record.truncated && record.num_steps == 0) return false;
    add_guidance(record, interventions, time_scale, dt_decision);
    writer.write(record);
    ++summary.written;
    summary.successes += record.success;
    summary.interventions += record.interventions;
    summary.human_seconds += record.human_seconds;
    progress.tick();
    return !summary.stopped;
  }
};

// The headless operators' sessions through the one episode runner. One episode at a
// time (run.jobs = 1): a session is a sequence, and a stop must cut the one episode in
// progress, whatever the thread count.
void record_headless(const Config& cfg, const std::vector<EpisodeJob>& jobs, const DeciderFactory& teammates,
                     SessionWriter& session) {
  Config one_at_a_time = cfg;
  one_at_a_time.run.jobs = 1;
  std::vector<int> interventions(jobs.size(), 0);
  size_t started = 0;  // one at a time: episodes start in job order
  EpisodeExtras extras;
  extras.decider = [&](Episode& episode) -> std::unique_ptr<Decider> {
    return std::make_unique<GuidedDecider>(episode, cfg.guide, teammates ? teammates(episode) : nullptr,
                                           interventions.at(started++));
  };
  extras.stop = guide_stop_requested;
  run_episodes(one_at_a_time, heuristic_team(cfg.guide.setting), cfg.guide.setting, jobs, extras,
               [&](int job, EpisodeRecord& record) { session.add(record, interventions[job]); });
}

// The person's sessions in the window, one episode after another.
void record_in_window(const Config& cfg, const std::vector<EpisodeJob>& jobs, const DeciderFactory& teammates,
                      SessionWriter& session) {
  GuideWindow window(cfg, "hns guide " + cfg.guide.setting.name());
  for (const EpisodeJob& job : jobs) {
    Episode episode(cfg.sim, cfg.guide.setting, job.seed, job.index);
    std::unique_ptr<Decider> mates = teammates ? teammates(episode) : nullptr;
    GuideSession guide(episode);
    const bool stopped = !window.run_episode(episode, guide, mates.get());
    EpisodeRecord record = episode.finish();
    record.truncated = stopped;
    if (!session.add(record, guide.interventions())) break;
  }
}

}  // namespace

GuideSummary record_guidance(const Config& cfg, const std::string& out, bool resume, const DeciderFactory& teammates) {
  const Setting setting = cfg.guide.setting;
  const bool headless = headless_operator(cfg.guide.operator_kind);
  const std::string config_yaml = to_yaml(cfg);
  DatasetWriter writer = resume ? DatasetWriter::resume(out, config_yaml) : DatasetWriter::create(out, config_yaml);
  const double dt_decision = cfg.sim.time.decision_every / static_cast<double>(cfg.sim.time.physics_hz);
  GuideSummary summary;
  const StopSignals signals;
  Progress progress("guide " + setting.name(), cfg.guide.episodes);
  // The episodes still to record (a resumed file keeps those it has).
  const uint64_t run_seed = setting_run_seed(cfg.guide.seed, setting);
  std::vector<EpisodeJob> jobs;
  for (int i = 0; i < cfg.guide.episodes; ++i) {
    if (writer.has(episode_name(setting, i))) {
      ++summary.skipped;
      progress.tick();
    } else {
      jobs.push_back({episode_seed(SeedPurpose::Human, run_seed, i), i});
    }
  }
  SessionWriter session{writer, summary, progress, headless ? 1.0 : cfg.guide.time_scale, dt_decision};
  if (headless)
    record_headless(cfg, jobs, teammates, session);
  else if (!jobs.empty())
    record_in_window(cfg, jobs, teammates, session);
  progress.finish();
  writer.close();
  return summary;
}

}  // namespace hns
