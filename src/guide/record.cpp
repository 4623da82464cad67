#include "hns/guide/record.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>

#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"
#include "hns/eval/runner.hpp"
#include "hns/guide/controls.hpp"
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

}  // namespace

// Guidance bookkeeping of a finished episode.
void add_guidance_stats(EpisodeRecord& r, int interventions, double time_scale, double dt_decision) {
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

struct GuideStopSignals::Saved {
  struct sigaction old_int {
  }, old_term{};
};

// SIGINT/SIGTERM stop the session like q while it runs; the old handlers come back after.
GuideStopSignals::GuideStopSignals() : saved_(std::make_unique<Saved>()) {
  stop_flag.store(false);
  struct sigaction a {};
  a.sa_handler = on_stop_signal;
  sigemptyset(&a.sa_mask);
  sigaction(SIGINT, &a, &saved_->old_int);
  sigaction(SIGTERM, &a, &saved_->old_term);
}

GuideStopSignals::~GuideStopSignals() {
  sigaction(SIGINT, &saved_->old_int, nullptr);
  sigaction(SIGTERM, &saved_->old_term, nullptr);
}

void request_guide_stop() { stop_flag.store(true); }
bool guide_stop_requested() { return stop_flag.load(); }

namespace {

// A headless operator (and the guided team's learned teammates, if any) at each
// decision step; it keeps its session's intervention count in `interventions`.
class GuidedDecider : public Decider {
 public:
  GuidedDecider(Episode& episode, const Config& cfg, std::unique_ptr<Decider> mates, int& interventions)
      : op_(make_operator(episode, cfg.guide, cfg.observation)), mates_(std::move(mates)), interventions_(interventions) {}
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
  bool replaying = false;  // a replayed session goes on past its truncated episodes
  bool add(EpisodeRecord& record, int interventions) {
    if (summary.stopped) return false;
    summary.stopped = record.truncated && !replaying;
    if (record.truncated && record.num_steps == 0) return false;
    add_guidance_stats(record, interventions, time_scale, dt_decision);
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
    return std::make_unique<GuidedDecider>(episode, cfg, teammates ? teammates(episode) : nullptr,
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
    record.operator_inputs = window.take_inputs();
    if (!session.add(record, guide.interventions())) break;
  }
}

// A person's recorded session played again: every episode of `source` with its
// keys and clicks at the decision steps they acted at, through the window's input
// path, up to where it ended (a stop, a lost connection); what the window or the
// page wrote is written again, byte for byte.
void record_replayed(const Config& cfg, const std::string& source, const DeciderFactory& teammates,
                     SessionWriter& session) {
  const DatasetReader reader(source);
  for (const std::string& name : reader.episodes()) {
    if (session.writer.has(name)) continue;  // --resume: kept from before
    const EpisodeRecord original = reader.read(name);
    if (!(original.setting == cfg.guide.setting))
      throw std::invalid_argument(source + ": episode " + name + " is " + original.setting.name() + ", guide.setting " +
                                  cfg.guide.setting.name());
    Episode episode(cfg.sim, original.setting, original.seed, original.index);
    std::unique_ptr<Decider> mates = teammates ? teammates(episode) : nullptr;
    GuideSession guide(episode);
    GuideControls controls = GuideControls::of(cfg);
    const std::vector<TimedInput> inputs = inputs_of_rows(original.operator_inputs);
    size_t next = 0;
    bool stopped = false;
    while (!episode.done() && !stopped) {
      episode.begin_decision_step();
      for (; next < inputs.size() && inputs[next].step == episode.decision_step() && !stopped; ++next)
        stopped = !controls.apply(guide, inputs[next].input, episode.decision_step());
      // Where the session was cut (a stop key, a lost connection, a signal).
      if (original.truncated && episode.decision_step() == original.num_steps) stopped = true;
      if (stopped) break;
      if (mates) mates->decide(episode);
      episode.run_decision_step();
    }
    EpisodeRecord record = episode.finish();
    record.truncated = stopped;
    record.operator_inputs = controls.take_log();
    record.participant = original.participant;
    record.session_minutes = original.session_minutes;
    session.add(record, guide.interventions());
  }
}

}  // namespace

GuideSummary record_guidance(const Config& cfg, const std::string& out, bool resume, const DeciderFactory& teammates,
                             const std::string& replay) {
  const Setting setting = cfg.guide.setting;
  const bool headless = headless_operator(cfg.guide.operator_kind);
  const std::string config_yaml = to_yaml(cfg);
  DatasetWriter writer = resume ? DatasetWriter::resume(out, config_yaml) : DatasetWriter::create(out, config_yaml);
  const double dt_decision = cfg.sim.time.decision_every / static_cast<double>(cfg.sim.time.physics_hz);
  GuideSummary summary;
  const GuideStopSignals signals;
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
  if (!replay.empty()) {
    session.replaying = true;
    record_replayed(cfg, replay, teammates, session);
  } else if (headless)
    record_headless(cfg, jobs, teammates, session);
  else if (!jobs.empty())
    record_in_window(cfg, jobs, teammates, session);
  progress.finish();
  writer.close();
  return summary;
}

}  // namespace hns
