#include "hns/learn/samples.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "hns/data/dataset.hpp"
#include "hns/policy/team.hpp"
#include "hns/render/observer.hpp"
#include "hns/sim/rng.hpp"
#include "hns/util/progress.hpp"

namespace hns {

namespace {

// Which stored rollout horizon is `horizon` decision steps; throws if none is.
int rollout_index(const EpisodeRecord& r, int horizon) {
  for (size_t k = 0; k < r.rollout_horizons.size(); ++k)
    if (r.rollout_horizons[k] == horizon) return static_cast<int>(k);
  throw std::invalid_argument("episode " + r.setting.name() + " #" + std::to_string(r.index) +
                              ": its rollout labels have no horizon " + std::to_string(horizon) +
                              " (train.horizon_il / horizon_long differ from the collect's)");
}

}  // namespace

SampleTargets make_targets(const EpisodeRecord& r, int t, int s, const TrainConfig& cfg) {
  SampleTargets out{};
  // Where seeker j is `horizon` steps after t: the heuristic team's rollout when the
  // episode is labelled with one, else where it actually went.
  const bool rollout = r.has_rollout();
  const int k_il = rollout ? rollout_index(r, cfg.horizon_il) : 0, k_long = rollout ? rollout_index(r, cfg.horizon_long) : 0;
  const auto future = [&](int j, int horizon, int k) {
    return rollout ? r.rollout_at(t, j, k) : r.seeker_pose(std::min(t + horizon, r.num_steps), j).position;
  };
  Vec2 il = future(s, cfg.horizon_il, k_il), own = future(s, cfg.horizon_long, k_long);
  // train.human_target = waypoint: a guided step's own targets are the operator's click.
  if (cfg.human_target == HumanTarget::Waypoint && r.controller_at(t, s) == static_cast<uint8_t>(ControllerKind::Human)) {
    const size_t at = (static_cast<size_t>(t) * r.seekers() + s) * 2;
    if (at + 1 < r.waypoint.size() && std::isfinite(r.waypoint[at]))
      il = own = Vec2(r.waypoint[at], r.waypoint[at + 1]);
  }
  out.own_il[0] = float(il.x()), out.own_il[1] = float(il.y());
  out.own_long[0] = float(own.x()), out.own_long[1] = float(own.y());
  // The team at t + horizon_long, nearest to this seeker first (itself, at distance 0).
  std::vector<Vec2> team(r.seekers());
  for (int j = 0; j < r.seekers(); ++j) team[j] = future(j, cfg.horizon_long, k_long);
  std::vector<int> order(r.seekers());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (a == s || b == s) return a == s && b != s;
    return (team[a] - own).squaredNorm() < (team[b] - own).squaredNorm();
  });
  const float pad = float(cfg.pad_sentinel);
  for (int k = 0; k < 4; ++k) {
    const bool present = k < static_cast<int>(order.size()) && k < cfg.max_seekers;
    const Vec2 p = present ? team[order[k]] : Vec2(pad, pad);
    out.team[2 * k] = present ? float(p.x()) : pad;
    out.team[2 * k + 1] = present ? float(p.y()) : pad;
    out.present[k] = present ? 1 : 0;
    out.seeker_of[k] = present ? static_cast<int8_t>(order[k]) : int8_t{-1};
  }
  // Relative targets: offsets from where the seeker is now (train.team_frame = own:
  // each teammate's from where that teammate is now); padding stays the sentinel.
  if (cfg.targets == Targets::Relative) {
    const auto shift = [&](float* xy, int j) {
      const Vec2 now = r.seeker_pose(t, j).position;
      xy[0] -= float(now.x()), xy[1] -= float(now.y());
    };
    shift(out.own_il, s), shift(out.own_long, s);
    const bool own_frame = cfg.team_frame == TeamFrame::Own;
    for (int k = 0; k < 4; ++k)
      if (out.present[k]) shift(out.team + 2 * k, own_frame ? order[k] : s);
  }
  // Direction targets (the paper's robots): the unit vector from each seeker's
  // position now to its future one; (0, 0) for one that does not move.
  if (cfg.targets == Targets::Direction) {
    const auto towards = [](float* xy, const Vec2& from) {
      const Vec2 d(xy[0] - from.x(), xy[1] - from.y());
      const double n = d.norm();
      xy[0] = n > 1e-6 ? float(d.x() / n) : 0.f;
      xy[1] = n > 1e-6 ? float(d.y() / n) : 0.f;
    };
    towards(out.own_il, r.seeker_pose(t, s).position);
    towards(out.own_long, r.seeker_pose(t, s).position);
    for (int k = 0; k < 4; ++k)
      if (out.present[k]) towards(out.team + 2 * k, r.seeker_pose(t, order[k]).position);
  }
  std::memcpy(out.mates, out.team + 2, sizeof out.mates);
  return out;
}

bool in_subset(uint64_t episode_seed, int t, int s, double fraction, int seed) {
  if (fraction >= 1.0) return true;
  const uint64_t key = derive_seed(derive_seed(derive_seed(episode_seed, static_cast<uint64_t>(seed)), t), s);
  return static_cast<double>(mix64(key) >> 11) * 0x1.0p-53 < fraction;
}

namespace {

// Whether a perturbation drove any seeker during [t, t + horizon): such futures
// are not the heuristic's choice, so they are no labels (their recoveries are kept).
bool perturbed_window(const EpisodeRecord& r, int t, int horizon) {
  for (int u = t; u < std::min(t + horizon, r.num_steps); ++u)
    for (int s = 0; s < r.seekers(); ++s)
      if (r.controller_at(u, s) == static_cast<uint8_t>(ControllerKind::Perturbed)) return true;
  return false;
}

// The last decision step of an episode that can be a sample: rollout labels exist
// for every step; recorded futures need t + horizon_il recorded. A truncated
// episode (guidance stopped) went on after its end: its last horizon_long steps
// have no recorded future, so they are left out.
int last_sample_step(const EpisodeRecord& r, const Config& cfg) {
  return r.has_rollout()  ? r.num_steps - 1
         : r.truncated    ? r.num_steps - cfg.train.horizon_long
                          : r.num_steps - cfg.train.horizon_il;
}

// Whether step t is left out for every seeker (past the last sample step, or in a
// perturbed window); then seeker s is kept where its subset draw says so.
bool step_excluded(const EpisodeRecord& r, int t, int last_t, const Config& cfg) {
  return t > last_t || (!r.has_rollout() && perturbed_window(r, t, cfg.train.horizon_long));
}

// Replays one episode and appends the kept samples' stacks and targets.
void add_episode(const EpisodeRecord& r, int episode_index, const Config& cfg, double subset, TeamObserver& observer,
                 SampleSet& out, bool with_next = false) {
  const int last_t = last_sample_step(r, cfg);
  // With next stacks: the sample seeker s took at t - 1 gets its stack at t.
  std::vector<long> waiting(r.seekers(), -1);
  replay_observed(r, observer, [&](int t, TeamObserver& o) {
    const bool excluded = step_excluded(r, t, last_t, cfg);
    for (int s = 0; s < r.seekers(); ++s) {
      if (waiting[s] >= 0) o.stack(s, out.next_stacks.data() + waiting[s] * out.stack_bytes);
      waiting[s] = -1;
      if (excluded || !in_subset(r.seed, t, s, subset, cfg.train.seed)) continue;
      const size_t offset = out.stacks.size();
      out.stacks.resize(offset + out.stack_bytes);
      o.stack(s, out.stacks.data() + offset);
      if (with_next) {
        out.next_stacks.resize(out.stacks.size());
        waiting[s] = static_cast<long>(offset / out.stack_bytes);
      }
      out.targets.push_back(make_targets(r, t, s, cfg.train));
      out.human.push_back(r.controller_at(t, s) == 1 ? 1 : 0);
      out.episode.push_back(episode_index);
      out.seeker.push_back(static_cast<uint8_t>(s));
      out.step.push_back(t);
      const Vec2 now = r.seeker_pose(t, s).position, past = r.seeker_pose(std::max(0, t - cfg.train.horizon_long), s).position;
      out.motion.push_back({float(now.x()), float(now.y()), float(past.x()), float(past.y())});
    }
  });
}

// Room for every stack the episodes can give (their steps times seekers, scaled by
// the subset with a margin), reserved once: growing a vector of stacks doubles
// it again and again, and every new buffer is copied into and page-faulted anew.
void reserve_stacks(const std::vector<EpisodeRecord>& records, double subset, bool with_next, SampleSet& set) {
  size_t samples = 0;
  for (const auto& r : records) samples += static_cast<size_t>(r.num_steps + 1) * r.seekers();
  if (subset < 1.0) samples = std::min(samples, static_cast<size_t>(samples * subset * 1.05) + 1024);
  set.stacks.reserve(samples * set.stack_bytes);
  if (with_next) set.next_stacks.reserve(samples * set.stack_bytes);
}

SampleSet empty_set(const Config& cfg) {
  SampleSet set;
  set.frames = cfg.observation.frames;
  set.size = cfg.observation.size;
  set.stack_bytes = static_cast<size_t>(set.frames) * 4 * set.size * set.size;
  return set;
}

}  // namespace

long count_samples(const EpisodeRecord& r, const Config& cfg, double subset) {
  const int last_t = last_sample_step(r, cfg);
  long n = 0;
  for (int t = 0; t <= r.num_steps; ++t) {
    if (step_excluded(r, t, last_t, cfg)) continue;
    for (int s = 0; s < r.seekers(); ++s) n += in_subset(r.seed, t, s, subset, cfg.train.seed) ? 1 : 0;
  }
  return n;
}

struct EpisodeSampler::Impl {
  Config cfg;
  TeamObserver observer;
  explicit Impl(const Config& c) : cfg(c), observer(c.sim, c.observation) {}
};

EpisodeSampler::EpisodeSampler(const Config& cfg) : impl_(std::make_unique<Impl>(cfg)) {}
EpisodeSampler::~EpisodeSampler() = default;

SampleSet EpisodeSampler::render(const EpisodeRecord& r, int episode_index, double subset, long samples) {
  SampleSet set = empty_set(impl_->cfg);
  set.stacks.reserve(static_cast<size_t>(samples) * set.stack_bytes);
  add_episode(r, episode_index, impl_->cfg, subset, impl_->observer, set);
  return set;
}

SampleSet samples_from_records(const std::vector<EpisodeRecord>& records, const Config& cfg, double subset,
                               bool with_next) {
  SampleSet set = empty_set(cfg);
  TeamObserver observer(cfg.sim, cfg.observation);
  reserve_stacks(records, subset, with_next, set);
  for (size_t i = 0; i < records.size(); ++i) add_episode(records[i], static_cast<int>(i), cfg, subset, observer, set, with_next);
  return set;
}

std::vector<std::pair<size_t, std::string>> select_episodes(const std::vector<std::string>& paths,
                                                            const EpisodeSelection& selection) {
  std::vector<std::pair<size_t, std::string>> episodes;
  std::vector<DatasetReader> readers;
  for (const auto& path : paths) readers.emplace_back(path);
  if (selection.minutes <= 0) {
    for (size_t d = 0; d < readers.size(); ++d) {
      const auto& names = readers[d].episodes();
      const size_t keep = std::max<size_t>(1, static_cast<size_t>(names.size() * selection.fraction + 0.5));
      for (size_t k = 0; k < std::min(keep, names.size()); ++k) episodes.emplace_back(d, names[k]);
    }
    return episodes;
  }
  // In turn from each dataset (setting), so every amount of guidance covers every setting.
  double total = 0.0, available = 0.0;
  size_t longest = 0;
  for (const auto& r : readers) longest = std::max(longest, r.episodes().size());
  bool full = false;
  for (size_t k = 0; k < longest; ++k)
    for (size_t d = 0; d < readers.size(); ++d) {
      if (k >= readers[d].episodes().size()) continue;
      const std::string& name = readers[d].episodes()[k];
      const double minutes = readers[d].read(name).wall_minutes;
      available += minutes;
      if (full || total + minutes > selection.minutes + 1e-9) {
        full = true;
        continue;
      }
      total += minutes;
      episodes.emplace_back(d, name);
    }
  if (available + 1e-9 < selection.minutes)
    throw std::invalid_argument("train.guidance_minutes=" + std::to_string(selection.minutes) + ": D_human holds " +
                             std::to_string(available) + " min of guidance only");
  return episodes;
}

SampleSet load_samples(const std::vector<std::string>& paths, const Config& cfg, const SampleFilter& filter,
                       const EpisodeSelection& selection) {
  SampleSet set = empty_set(cfg);
  TeamObserver observer(cfg.sim, cfg.observation);
  const std::vector<std::pair<size_t, std::string>> episodes = select_episodes(paths, selection);
  std::vector<DatasetReader> readers;
  for (const auto& path : paths) readers.emplace_back(path);
  // The records first (poses only, small), so the stacks are reserved once.
  std::vector<EpisodeRecord> records;
  for (const auto& [reader, name] : episodes) records.push_back(readers[reader].read(name));
  reserve_stacks(records, filter.subset, false, set);
  Progress progress("render samples", static_cast<long>(episodes.size()));
  for (size_t i = 0; i < records.size(); ++i) {
    add_episode(records[i], static_cast<int>(i), cfg, filter.subset, observer, set);
    progress.tick();
  }
  progress.finish();
  return set;
}

std::vector<uint8_t> validation_mask(int episodes, double val_fraction, int seed) {
  // A seeded shuffle of the episodes; the first val_fraction of them validate.
  std::vector<int> order(episodes);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(derive_seed(static_cast<uint64_t>(seed), 0x5117));
  shuffle(order, rng);
  const int n_val = std::min(episodes, static_cast<int>(episodes * val_fraction + 0.5));
  std::vector<uint8_t> is_val(episodes, 0);
  for (int k = 0; k < n_val; ++k) is_val[order[k]] = 1;
  return is_val;
}

Split split_by_episode(const std::vector<int>& episode, double val_fraction, int seed) {
  const int episodes = episode.empty() ? 0 : *std::max_element(episode.begin(), episode.end()) + 1;
  const std::vector<uint8_t> is_val = validation_mask(episodes, val_fraction, seed);
  Split split;
  for (size_t i = 0; i < episode.size(); ++i) (is_val[episode[i]] ? split.val : split.train).push_back(i);
  return split;
}

std::vector<std::vector<size_t>> epoch_batches(std::vector<size_t> pool, int batch, uint64_t seed) {
  Rng rng(seed);
  shuffle(pool, rng);
  std::vector<std::vector<size_t>> batches;
  for (size_t s = 0; s < pool.size(); s += batch)
    batches.emplace_back(pool.begin() + s, pool.begin() + std::min(pool.size(), s + batch));
  return batches;
}

std::vector<BalancedStep> balanced_epoch(const SampleSet& set, const std::vector<size_t>& pool, int batch,
                                         uint64_t seed) {
  std::vector<size_t> human, heuristic;
  for (size_t i : pool) (set.human[i] ? human : heuristic).push_back(i);
  if (heuristic.empty()) heuristic = human;
  std::vector<BalancedStep> steps;
  if (human.empty()) return steps;
  const auto h = epoch_batches(human, batch, derive_seed(seed, 1));
  // Heuristic batches of the same sizes, cycling through a shuffled pass.
  std::vector<size_t> order = epoch_batches(heuristic, static_cast<int>(heuristic.size()), derive_seed(seed, 2))[0];
  size_t next = 0;
  for (const auto& hb : h) {
    BalancedStep step{hb, {}};
    for (size_t k = 0; k < hb.size(); ++k) step.heuristic.push_back(order[next++ % order.size()]);
    steps.push_back(std::move(step));
  }
  return steps;
}

}  // namespace hns
