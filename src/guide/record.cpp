#include "hns/guide/record.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>

#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"
#include "hns/guide/operator.hpp"
#include "hns/guide/window.hpp"
#include "hns/util/progress.hpp"

namespace hns {

std::string display_problem() {
  const char* x = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((x && *x) || (wayland && *wayland)) return "";
  return "no display for the guide window: run under a display (e.g. xvfb-run hns guide ...) or use --operator planner or scripted";
}

namespace {

std::atomic<bool> stop_flag{false};
extern "C" void on_stop_signal(int) { stop_flag.store(true); }

// SIGINT/SIGTERM stop the session like q while it runs; the old handlers come back after.
struct StopSignals {
  struct sigaction old_int {}, old_term {};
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

GuideSummary record_guidance(const Config& cfg, const std::string& out, bool resume,
                             const DeciderFactory& teammates) {
  const Setting setting = cfg.guide.setting;
  const bool headless = headless_operator(cfg.guide.operator_kind);
  const std::string config_yaml = to_yaml(cfg);
  DatasetWriter writer = resume ? DatasetWriter::resume(out, config_yaml) : DatasetWriter::create(out, config_yaml);
  const double dt_decision = cfg.sim.time.decision_every / static_cast<double>(cfg.sim.time.physics_hz);
  std::unique_ptr<GuideWindow> window;
  if (!headless) window = std::make_unique<GuideWindow>(cfg, "hns guide " + setting.name());
  GuideSummary summary;
  const StopSignals signals;
  Progress progress("guide " + setting.name(), cfg.guide.episodes);
  const uint64_t run_seed = setting_run_seed(cfg.guide.seed, setting);
  for (int i = 0; i < cfg.guide.episodes; ++i) {
    if (writer.has(episode_name(setting, i))) {
      ++summary.skipped;
      progress.tick();
      continue;
    }
    Episode episode(cfg.sim, setting, episode_seed(SeedPurpose::Human, run_seed, i), i);
    int interventions = 0;
    std::unique_ptr<Decider> mates = teammates ? teammates(episode) : nullptr;
    if (headless) {
      const std::unique_ptr<Operator> op = make_operator(episode, cfg.guide);
      while (!episode.done()) {
        if ((summary.stopped = guide_stop_requested())) break;
        episode.begin_decision_step();
        op->decide(episode);
        if (mates) mates->decide(episode);
        episode.run_decision_step();
      }
      interventions = op->session().interventions();
    } else {
      GuideSession session(episode);
      summary.stopped = !window->run_episode(episode, session, mates.get());
      interventions = session.interventions();
    }
    // A stop keeps the episode in progress, truncated (nothing if not one step ran).
    if (summary.stopped && episode.decision_step() == 0) break;
    EpisodeRecord record = episode.finish();
    record.truncated = summary.stopped;
    add_guidance(record, interventions, headless ? 1.0 : cfg.guide.time_scale, dt_decision);
    writer.write(record);
    ++summary.written;
    summary.successes += record.success;
    summary.interventions += record.interventions;
    summary.human_seconds += record.human_seconds;
    progress.tick();
    if (summary.stopped) break;
  }
  progress.finish();
  writer.close();
  return summary;
}

}  // namespace hns
