#include "hns/learn/analyze_team.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "checkpoint.hpp"
#include "hns/data/dataset.hpp"
#include "hns/learn/errors.hpp"
#include "hns/learn/model.hpp"

namespace hns {

namespace {

constexpr int kSlots = 4;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Vec2 position(const EpisodeRecord& r, int t, int j) { return r.seeker_pose(t, j).position; }

// A seeker's future world position as the label of its team pair, as make_targets
// writes it: world, offset from the reference seeker (team_frame = reference) or from
// itself (own), or the unit direction from itself.
Vec2 as_label(const Vec2& future, const Vec2& mate_now, const Vec2& own_now, const TrainConfig& t) {
  if (t.targets == Targets::World) return future;
  if (t.targets == Targets::Relative) return future - (t.team_frame == TeamFrame::Own ? mate_now : own_now);
  const Vec2 d = future - mate_now;
  return d.norm() > 1e-6 ? Vec2(d / d.norm()) : Vec2::Zero();
}

// Where seeker j is `horizon` steps after t at its velocity over the last `horizon`
// steps; early in an episode over the steps there are (scaled to the horizon); at t = 0
// where it stands.
Vec2 constant_velocity(const EpisodeRecord& r, int t, int j, int horizon) {
  const int from = std::max(0, t - horizon);
  if (from == t) return position(r, t, j);
  const Vec2 now = position(r, t, j);
  return now + (now - position(r, from, j)) * (static_cast<double>(horizon) / (t - from));
}

// Running sums of one slot's errors.
struct SlotSums {
  double network = 0, still = 0, velocity = 0, bound = 0, network_on_bound = 0;
  long samples = 0, network_samples = 0, bound_samples = 0;
};

double mean(double sum, long n) { return n > 0 ? sum / static_cast<double>(n) : kNan; }

Vec2 pair_of(const float* xy) { return Vec2(xy[0], xy[1]); }

// Position in the pool of each (episode, step, seeker) sample.
using SampleKey = std::tuple<int, int, int>;
std::map<SampleKey, size_t> pool_positions(const SampleSet& set, const std::vector<size_t>& pool) {
  std::map<SampleKey, size_t> at;
  for (size_t p = 0; p < pool.size(); ++p) {
    const size_t i = pool[p];
    at.emplace(SampleKey{set.episode[i], set.step[i], set.seeker[i]}, p);
  }
  return at;
}

// Slot k's bound for sample pool[p]: the teammate's own sample at the same step, its
// own-slot prediction moved into this pair's frame (the reference frame measures from
// the seeker, the teammate's own slot from the teammate). False without a match.
bool own_map_prediction(const SampleSet& set, const std::vector<size_t>& pool,
                        const std::vector<std::array<float, 8>>& predicted, const std::map<SampleKey, size_t>& at,
                        size_t p, int k, const Vec2& mate_now, const Vec2& own_now, const TrainConfig& t, Vec2& out) {
  const size_t i = pool[p];
  const auto match = at.find(SampleKey{set.episode[i], set.step[i], set.targets[i].seeker_of[k]});
  if (match == at.end() || !std::isfinite(predicted[match->second][0])) return false;
  out = pair_of(predicted[match->second].data());
  if (t.targets == Targets::Relative && t.team_frame == TeamFrame::Reference) out += mate_now - own_now;
  return true;
}

// Adds sample pool[p]'s pair k (a real seeker) to its slot's sums.
void add_pair(const SampleSet& set, const std::vector<EpisodeRecord>& records, const std::vector<size_t>& pool,
              const std::vector<std::array<float, 8>>& predicted, const std::map<SampleKey, size_t>& at, size_t p,
              int k, const TrainConfig& t, SlotSums& sums) {
  const size_t i = pool[p];
  const EpisodeRecord& r = records[set.episode[i]];
  const int step = set.step[i], mate = set.targets[i].seeker_of[k];
  const Vec2 label = pair_of(set.targets[i].team + 2 * k);
  const Vec2 own_now = position(r, step, set.seeker[i]), mate_now = position(r, step, mate);
  sums.samples += 1;
  sums.still += (as_label(mate_now, mate_now, own_now, t) - label).norm();
  sums.velocity += (as_label(constant_velocity(r, step, mate, t.horizon_long), mate_now, own_now, t) - label).norm();
  const Vec2 net = pair_of(predicted[p].data() + 2 * k);
  const bool has_net = std::isfinite(net.x());
  if (has_net) sums.network += (net - label).norm(), sums.network_samples += 1;
  // The bound: teammates only, and only where the network has an own slot.
  Vec2 bound;
  if (k == 0 || !has_net || !own_map_prediction(set, pool, predicted, at, p, k, mate_now, own_now, t, bound)) return;
  sums.bound += (bound - label).norm();
  sums.network_on_bound += (net - label).norm();
  sums.bound_samples += 1;
}

// The team network's checkpoint of a run folder (PE-T's team stage, else the teammate
// network of PE-N and PE-H), or the checkpoint named.
std::string team_checkpoint(const std::string& run_or_checkpoint, const Config& cfg) {
  if (!std::filesystem::is_directory(run_or_checkpoint)) return run_or_checkpoint;
  for (const char* stage : {"team", "mates"}) {
    const std::string path = run_or_checkpoint + "/stages/" + stage + "/best.pt";
    if (std::filesystem::exists(path)) return path;
  }
  throw TrainError(run_or_checkpoint + ": no team stage (stages/team or stages/mates; its method is " +
                   choice_name(cfg.train.method) +
                   "): analyze team measures PE-T's team stage or PE-N's and PE-H's teammate network");
}

// The held-out episodes of the datasets, split as hns train splits them (by episode,
// in load order: split_by_episode's validation_mask), each with its record.
std::vector<EpisodeRecord> held_out_records(const std::vector<std::string>& paths, const TrainConfig& t) {
  std::vector<DatasetReader> readers;
  for (const auto& path : paths) readers.emplace_back(path);
  const auto episodes = select_episodes(paths, {});
  const std::vector<uint8_t> is_val = validation_mask(static_cast<int>(episodes.size()), t.val_fraction, t.seed);
  std::vector<EpisodeRecord> records;
  for (size_t e = 0; e < episodes.size(); ++e)
    if (is_val[e]) records.push_back(readers[episodes[e].first].read(episodes[e].second));
  if (records.empty())
    throw TrainError("no held-out episodes: train.val_fraction=" + std::to_string(t.val_fraction) + " of " +
                     std::to_string(episodes.size()) + " episodes validates none");
  return records;
}

// The network's team pairs for every sample, in batches of 128; a teammate network's
// 6 outputs are slots 1-3 (its slot 0 NaN).
std::vector<std::array<float, 8>> predict_team(PolicyNet& net, const SampleSet& set) {
  torch::NoGradGuard no_grad;
  net->eval();
  const int first = net->outputs == 8 ? 0 : 1;
  std::vector<std::array<float, 8>> predicted(set.size_n());
  for (size_t start = 0; start < set.size_n(); start += 128) {
    std::vector<const uint8_t*> stacks;
    for (size_t i = start; i < std::min(set.size_n(), start + 128); ++i) stacks.push_back(set.stack(i));
    const torch::Tensor y = net->forward(to_input(stacks, set.frames * 4, set.size, torch::kCPU)).contiguous();
    const float* v = y.data_ptr<float>();
    for (size_t b = 0; b < stacks.size(); ++b) {
      std::array<float, 8>& out = predicted[start + b];
      out.fill(std::numeric_limits<float>::quiet_NaN());
      std::copy(v + b * net->outputs, v + (b + 1) * net->outputs, out.begin() + 2 * first);
    }
  }
  return predicted;
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", v);
  return text;
}

}  // namespace

const char* team_slot_name(size_t slot) {
  static const char* names[] = {"own", "teammate 1", "teammate 2", "teammate 3"};
  return slot < kSlots ? names[slot] : "?";
}

std::vector<TeamSlot> team_slots(const SampleSet& set, const std::vector<EpisodeRecord>& records,
                                 const std::vector<size_t>& pool, const std::vector<std::array<float, 8>>& predicted,
                                 const TrainConfig& t) {
  const std::map<SampleKey, size_t> at = pool_positions(set, pool);
  std::vector<SlotSums> sums(kSlots);
  for (size_t p = 0; p < pool.size(); ++p)
    for (int k = 0; k < kSlots; ++k)
      if (set.targets[pool[p]].present[k]) add_pair(set, records, pool, predicted, at, p, k, t, sums[k]);
  // The sums as means.
  std::vector<TeamSlot> slots;
  for (const SlotSums& s : sums)
    slots.push_back({s.samples, mean(s.network, s.network_samples), mean(s.still, s.samples),
                     mean(s.velocity, s.samples), mean(s.bound, s.bound_samples), s.bound_samples,
                     mean(s.network_on_bound, s.bound_samples)});
  return slots;
}

TeamReport analyze_team(const std::string& run_or_checkpoint, const std::vector<std::string>& data, const Config& cfg) {
  set_torch_threads(cfg.train.threads);
  TeamReport r;
  r.checkpoint = team_checkpoint(run_or_checkpoint, cfg);
  CheckpointMeta meta;
  PolicyNet net = load_checkpoint(r.checkpoint, &meta);
  r.stage = meta.stage;
  // A team network predicts 8 (team) or 6 (teammates) numbers in the config's target frame.
  if (net->kind != NetKind::Single || (meta.outputs != 8 && meta.outputs != 6))
    throw TrainError(r.checkpoint + ": stage " + meta.stage + " of " + meta.method +
                     " predicts no team (analyze team reads a team or mates stage's checkpoint)");
  check_input_spec(meta, cfg.observation, r.checkpoint);
  if (meta.targets != cfg.train.targets)
    throw TrainError(r.checkpoint + ": trained on train.targets=" + choice_name(meta.targets) + ", the config gives " +
                     choice_name(cfg.train.targets) + " (give the run's config.yaml)");
  // The held-out episodes only: the split is by episode, so their samples are the run's validation samples.
  const std::vector<EpisodeRecord> records = held_out_records(data, cfg.train);
  const SampleSet set = samples_from_records(records, cfg, cfg.train.subset);
  std::vector<size_t> pool(set.size_n());
  for (size_t i = 0; i < pool.size(); ++i) pool[i] = i;
  r.slots = team_slots(set, records, pool, predict_team(net, set), cfg.train);
  r.samples = static_cast<long>(set.size_n());
  r.episodes = static_cast<int>(std::set<int>(set.episode.begin(), set.episode.end()).size());
  return r;
}

std::string team_report_csv(const TeamReport& r) {
  std::string csv = "slot,samples,network_m,standing_still_m,constant_velocity_m,own_map_bound_m,bound_samples\n";
  for (size_t k = 0; k < r.slots.size(); ++k) {
    const TeamSlot& s = r.slots[k];
    csv += std::string(team_slot_name(k)) + "," + std::to_string(s.samples) + "," + csv_number(s.network) + "," +
           csv_number(s.standing_still) + "," + csv_number(s.constant_velocity) + "," + csv_number(s.own_map_bound) +
           "," + std::to_string(s.bound_samples) + "\n";
  }
  return csv;
}

}  // namespace hns
