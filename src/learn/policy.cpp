#include "hns/learn/policy.hpp"

#include <ATen/autocast_mode.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include "checkpoint.hpp"
#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"
#include "hns/learn/train.hpp"
#include "hns/render/seeker_maps.hpp"
#include "hns/util/progress.hpp"
#include "hns/util/text.hpp"

namespace fs = std::filesystem;

namespace hns {

struct LearnedPolicy::Impl {
  std::string path;
  CheckpointMeta meta;
  PolicyNet net{nullptr};
  torch::Device device{torch::kCPU};
  bool bf16 = false;
};

namespace {

// CPU autocast to bfloat16 for one forward pass, restoring the thread's previous state.
class CpuBf16Autocast {
 public:
  explicit CpuBf16Autocast(bool on) : on_(on) {
    if (!on_) return;
    was_enabled_ = at::autocast::is_cpu_enabled();
    was_dtype_ = at::autocast::get_autocast_cpu_dtype();
    at::autocast::set_cpu_enabled(true);
    at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
  }
  ~CpuBf16Autocast() {
    if (!on_) return;
    at::autocast::set_cpu_enabled(was_enabled_);
    at::autocast::set_autocast_cpu_dtype(was_dtype_);
    // The bf16 copies of the weights stay cached (autocast keys them by the fp32
    // weight, which they keep alive) until the policy goes: casting 11 M weights
    // again on every batch was a fifth of a learned team's evaluation. Same
    // casts, same results.
  }
  CpuBf16Autocast(const CpuBf16Autocast&) = delete;
  CpuBf16Autocast& operator=(const CpuBf16Autocast&) = delete;

 private:
  bool on_;
  bool was_enabled_ = false;
  at::ScalarType was_dtype_ = at::kBFloat16;
};

}  // namespace

LearnedPolicy::LearnedPolicy(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
// Autocast's cache would otherwise keep this policy's bf16 weights for the life
// of the thread (a Python session loading policy after policy); the policies
// still in use cast theirs again on their next batch.
LearnedPolicy::~LearnedPolicy() {
  if (impl_ && impl_->bf16) at::autocast::clear_cache();
}
const std::string& LearnedPolicy::path() const { return impl_->path; }
const std::string& LearnedPolicy::method() const { return impl_->meta.method; }

std::shared_ptr<LearnedPolicy> LearnedPolicy::load(const std::string& where, const Config& cfg) {
  const std::string file = policy_file(where);
  check_device(cfg.train.device);
  auto impl = std::make_unique<Impl>();
  impl->path = where;
  impl->net = load_checkpoint(file, &impl->meta);
  const auto& m = impl->meta;
  check_input_spec(m, cfg.observation, file);
  if (m.outputs != 2) throw TrainError(file + ": stage '" + m.stage + "' predicts " + std::to_string(m.outputs) +
                                       " values, not a position: use the run's policy.pt");
  impl->device = torch::Device(cfg.train.device == "cuda" ? torch::kCUDA : torch::kCPU);
  impl->bf16 = cfg.eval.precision == "bf16";
  if (impl->bf16 && impl->device.is_cuda())
    throw TrainError("eval.precision=bf16 runs on the cpu only; use fp32 with train.device=cuda");
  // Without avx512_bf16 (or AMX) oneDNN emulates bf16: 23x slower than fp32 on an
  // AVX2-only EPYC (hns bench infer). Said once; the choice stays the user's (results differ).
  static bool warned = false;
  if (impl->bf16 && !warned && !__builtin_cpu_supports("avx512bf16")) {
    warned = true;
    std::fprintf(stderr, "hns: warning: eval.precision=bf16 on a CPU without avx512_bf16 is emulated and much slower "
                         "than fp32 (hns bench infer measures both)\n");
  }
  impl->net->to(impl->device);
  // Weights in the layout of the channels-last inputs predict() builds.
  if (impl->device.is_cpu()) to_channels_last(*impl->net);
  impl->net->eval();
  return std::shared_ptr<LearnedPolicy>(new LearnedPolicy(std::move(impl)));
}

Vec2 waypoint_of(const Vec2& output, const Vec2& position, const std::string& targets, double direction_step) {
  if (targets == "relative") return position + output;
  if (targets != "direction") return output;
  // A direction is followed direction_step along it (the paper's robots: 0.5 m).
  const double n = output.norm();
  return n > 1e-6 ? Vec2(position + output * (direction_step / n)) : position;
}

int LearnedPolicy::input_channels() const { return impl_->meta.channels; }
int LearnedPolicy::input_size() const { return impl_->meta.size; }

std::vector<Vec2> LearnedPolicy::predict(const uint8_t* stacks, const std::vector<Vec2>& positions) {
  torch::InferenceMode inference;
  const auto& m = impl_->meta;
  const int n = static_cast<int>(positions.size());
  // Channels-last input: oneDNN's convolutions ran ~1.2x faster on it (fp32, 32 x 32, batch 128).
  const torch::Tensor input = to_input(stacks, n, m.channels, m.size, impl_->device, true);
  torch::Tensor out;
  {
    CpuBf16Autocast autocast(impl_->bf16);
    out = impl_->net->forward(input);
  }
  out = out.to(torch::kCPU, torch::kFloat32).contiguous();
  std::vector<Vec2> targets(n);
  const float* p = out.data_ptr<float>();
  for (int i = 0; i < n; ++i) targets[i] = waypoint_of(Vec2(p[2 * i], p[2 * i + 1]), positions[i], m.targets, m.direction_step);
  return targets;
}

TeamSpec parse_team(const std::string& policy, const std::string& team, const Setting& setting, const Config& cfg) {
  std::vector<std::pair<std::string, std::string>> parts;  // label, path
  for (const std::string& item : split_list(policy)) {
    const auto eq = item.find('=');
    const std::string path = eq == std::string::npos ? item : item.substr(eq + 1);
    std::string label = eq == std::string::npos ? fs::path(path).filename().string() : item.substr(0, eq);
    if (label.empty()) label = path;
    parts.emplace_back(label, path);
  }
  TeamSpec spec;
  std::vector<int> counts;
  if (team.empty() || team == "single") {
    if (parts.size() != 1) throw TrainError("--policy lists " + std::to_string(parts.size()) + " policies: give --team k+m");
    counts = {setting.seekers};
    spec.team = "single";
  } else {
    int total = 0;
    for (const std::string& k : split_list(team, '+')) {
      if (k.empty() || k.find_first_not_of("0123456789") != std::string::npos)
        throw TrainError("--team '" + team + "': expected k+m such as 2+1");
      counts.push_back(std::stoi(k));
      total += counts.back();
    }
    if (total != setting.seekers)
      throw TrainError("--team '" + team + "' has " + std::to_string(total) + " seekers, setting " + setting.name() +
                       " has " + std::to_string(setting.seekers));
    if (counts.size() != parts.size())
      throw TrainError("--team '" + team + "' has " + std::to_string(counts.size()) + " groups but --policy lists " +
                       std::to_string(parts.size()));
    spec.team = team;
  }
  for (size_t g = 0; g < parts.size(); ++g) {
    spec.label += (g ? "+" : "") + parts[g].first;
    const auto loaded = parts[g].second == "heuristic" ? nullptr : LearnedPolicy::load(parts[g].second, cfg);
    for (int k = 0; k < counts[g]; ++k) spec.per_seeker.push_back(loaded);
  }
  return spec;
}

namespace {

// One episode in flight, with its own renderer, maps and frame histories.
struct Slot {
  int index = -1;
  std::unique_ptr<Episode> episode;
  std::unique_ptr<SceneRenderer> renderer;
  std::unique_ptr<SeekerMaps> maps;
  std::vector<FrameHistory> histories;
  std::unique_ptr<Decider> decider;
};


}  // namespace

namespace {

class LearnedTeammates : public Decider {
 public:
  LearnedTeammates(const Config& cfg, const TeamSpec& team, Episode& episode)
      : cfg_(cfg), team_(team), renderer_(cfg.sim, cfg.observation.size), maps_(cfg.sim, cfg.observation, renderer_) {
    const int S = static_cast<int>(episode.world().seekers().size());
    maps_.begin_episode(episode.world().map().obstacles, S);
    histories_.assign(S, FrameHistory(cfg.observation.frames, cfg.observation.frame_spacing, cfg.observation.size));
  }
  void decide(Episode& episode) override {
    maps_.update(state_of(episode.world()));
    for (size_t s = 0; s < histories_.size(); ++s) histories_[s].push(maps_.planes(static_cast<int>(s)));
    // One forward pass per policy for all the seekers it drives at this step.
    std::vector<LearnedPolicy*> done;
    for (size_t first = 0; first < histories_.size(); ++first) {
      LearnedPolicy* policy = team_.per_seeker[first].get();
      if (!policy || std::find(done.begin(), done.end(), policy) != done.end()) continue;
      done.push_back(policy);
      std::vector<int> seekers;
      std::vector<Vec2> positions;
      for (size_t s = first; s < histories_.size(); ++s) {
        if (team_.per_seeker[s].get() != policy || episode.team().slots()[s].kind == ControllerKind::Human) continue;
        seekers.push_back(static_cast<int>(s));
        positions.push_back(episode.world().seekers()[s].pose.position);
      }
      if (seekers.empty()) continue;
      const size_t bytes = histories_[0].stack_bytes();
      stacks_.resize(seekers.size() * bytes);
      for (size_t i = 0; i < seekers.size(); ++i) histories_[seekers[i]].stack(stacks_.data() + i * bytes);
      const std::vector<Vec2> targets = policy->predict(stacks_.data(), positions);
      for (size_t i = 0; i < seekers.size(); ++i)
        episode.team().command(episode.world(), seekers[i], targets[i], ControllerKind::Learned);
    }
  }

 private:
  Config cfg_;
  TeamSpec team_;
  SceneRenderer renderer_;
  SeekerMaps maps_;
  std::vector<FrameHistory> histories_;
  std::vector<uint8_t> stacks_;
};

}  // namespace

DeciderFactory learned_teammates(const Config& cfg, const TeamSpec& team) {
  return [cfg, team](Episode& episode) -> std::unique_ptr<Decider> {
    return std::make_unique<LearnedTeammates>(cfg, team, episode);
  };
}

namespace {

// Each seeker's policy group (-1: its own heuristic) and the distinct policies.
struct PolicyGroups {
  std::vector<std::shared_ptr<LearnedPolicy>> policies;
  std::vector<int> group;
};
PolicyGroups group_policies(const TeamSpec& team) {
  PolicyGroups g;
  for (const auto& p : team.per_seeker) {
    if (!p) {
      g.group.push_back(-1);
      continue;
    }
    auto it = std::find(g.policies.begin(), g.policies.end(), p);
    if (it == g.policies.end()) it = g.policies.insert(g.policies.end(), p);
    g.group.push_back(static_cast<int>(it - g.policies.begin()));
  }
  return g;
}

}  // namespace

long play_team_episodes(const Config& cfg, const TeamSpec& team, const Setting& setting,
                        const std::vector<EpisodeJob>& jobs, const DeciderFactory& make_decider,
                        const std::vector<int>& rollout_horizons, const EpisodeDone& done) {
  const int S = setting.seekers;
  if (static_cast<int>(team.per_seeker.size()) != S) throw TrainError("team size does not match the setting");
  const PolicyGroups groups = group_policies(team);
  // Enough episodes in lockstep for batches the network runs efficiently: the
  // jobs share one pool, so batches stay full until the last episodes.
  const int lanes = 128;
  const size_t stack_bytes = static_cast<size_t>(cfg.observation.frames) * 4 * cfg.observation.size * cfg.observation.size;
  const int total = static_cast<int>(jobs.size());
  long decisions = 0;
  std::vector<Slot> slots(std::min(lanes, total));
  int next = 0;
  auto start = [&](Slot& slot) {
    if (next >= total) {
      slot.index = -1;
      return;
    }
    slot.index = next++;
    slot.episode = std::make_unique<Episode>(cfg.sim, setting, jobs[slot.index].seed, jobs[slot.index].index);
    if (!rollout_horizons.empty()) slot.episode->label_rollouts(rollout_horizons);
    if (!slot.renderer) {
      slot.renderer = std::make_unique<SceneRenderer>(cfg.sim, cfg.observation.size);
      slot.maps = std::make_unique<SeekerMaps>(cfg.sim, cfg.observation, *slot.renderer);
      slot.histories.assign(S, FrameHistory(cfg.observation.frames, cfg.observation.frame_spacing, cfg.observation.size));
    }
    slot.maps->begin_episode(slot.episode->world().map().obstacles, S);
    for (auto& h : slot.histories) h.clear();
    slot.decider = make_decider ? make_decider(*slot.episode) : nullptr;
  };
  for (auto& slot : slots) start(slot);
  std::vector<uint8_t> batch;
  for (;;) {
    bool any = false;
    // Observe: every active episode's maps, then one forward pass per policy.
    std::vector<std::vector<std::pair<Slot*, int>>> requests(groups.policies.size());
    for (auto& slot : slots) {
      if (slot.index < 0) continue;
      any = true;
      slot.episode->begin_decision_step();
      slot.maps->update(state_of(slot.episode->world()));
      for (int s = 0; s < S; ++s) {
        slot.histories[s].push(slot.maps->planes(s));
        if (groups.group[s] >= 0) requests[groups.group[s]].emplace_back(&slot, s);
      }
    }
    if (!any) break;
    for (size_t g = 0; g < groups.policies.size(); ++g) {
      if (requests[g].empty()) continue;
      batch.resize(requests[g].size() * stack_bytes);
      std::vector<Vec2> positions;
      for (size_t i = 0; i < requests[g].size(); ++i) {
        const auto [slot, s] = requests[g][i];
        slot->histories[s].stack(batch.data() + i * stack_bytes);
        positions.push_back(slot->episode->world().seekers()[s].pose.position);
      }
      const auto targets = groups.policies[g]->predict(batch.data(), positions);
      for (size_t i = 0; i < requests[g].size(); ++i) {
        Slot& slot = *requests[g][i].first;
        slot.episode->team().command(slot.episode->world(), requests[g][i].second, targets[i], ControllerKind::Learned);
      }
      decisions += static_cast<long>(requests[g].size());
    }
    // Act: an operator may take over, then the physics steps run.
    for (auto& slot : slots) {
      if (slot.index < 0) continue;
      if (slot.decider) slot.decider->decide(*slot.episode);
      slot.episode->run_decision_step();
      if (!slot.episode->done()) continue;
      EpisodeRecord record = slot.episode->finish();
      done(slot.index, record);
      start(slot);
    }
  }
  return decisions;
}

EvalResult evaluate_team(const Config& cfg, const TeamSpec& team, const DeciderFactory& make_decider,
                         LearnedEvalStats* stats, const Shard& shard, const EpisodeSink& keep) {
  set_torch_threads(cfg.train.threads);
  EvalResult result;
  result.setting = parse_setting(cfg.eval.setting);
  result.policy = team.label;
  result.team = team.team;
  result.shard = shard;
  // The episodes of every seed (of the shard), seed by seed; job_seed[j] is job j's seed.
  const int per_seed = cfg.eval.episodes;
  std::vector<EpisodeJob> jobs;
  std::vector<int> job_seed;
  for (int k = 0; k < cfg.eval.seeds; ++k)
    for (int i = 0; i < per_seed; ++i)
      if (eval_shard_contains(shard, k, per_seed, i)) {
        jobs.push_back({eval_episode_seed(cfg.eval.first_seed + k, result.setting, i), i});
        job_seed.push_back(k);
      }
  Progress progress("eval " + result.setting.name(), static_cast<long>(jobs.size()));
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<EpisodeOutcome> outcomes(jobs.size());
  // Kept episodes go out in job order, whatever order they finish in.
  std::map<int, EpisodeRecord> finished;
  int next_keep = 0;
  const long decisions = play_team_episodes(cfg, team, result.setting, jobs, make_decider, {},
                                            [&](int j, EpisodeRecord& record) {
                                              outcomes[j] = outcome_of(record);
                                              progress.tick();
                                              if (!keep) return;
                                              finished.emplace(j, std::move(record));
                                              for (auto it = finished.find(next_keep); it != finished.end();
                                                   it = finished.find(next_keep)) {
                                                keep(it->second, job_seed[next_keep]);
                                                finished.erase(it);
                                                ++next_keep;
                                              }
                                            });
  for (int k = 0; k < cfg.eval.seeds; ++k) {
    std::vector<EpisodeOutcome> seed_outcomes;
    for (size_t j = 0; j < jobs.size(); ++j)
      if (job_seed[j] == k) seed_outcomes.push_back(outcomes[j]);
    result.seeds.push_back(summarise_seed(cfg.eval.first_seed + k, seed_outcomes));
  }
  progress.finish();
  summarise_seeds(result);
  if (stats) {
    stats->decisions = decisions;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return result;
}

CollectSummary collect_with_policy(const Config& cfg, const std::string& out, bool resume) {
  set_torch_threads(cfg.train.threads);
  const std::vector<Setting> settings = parse_settings(cfg.collect.settings);
  const std::string config_yaml = to_yaml(cfg);
  DatasetWriter writer = resume ? DatasetWriter::resume(out, config_yaml) : DatasetWriter::create(out, config_yaml);
  // Learned seekers' states are only worth keeping with labels of what to do there.
  const std::vector<int> horizons = cfg.collect.label == "rollout" ? rollout_horizons(cfg.train) : std::vector<int>{};
  CollectSummary summary;
  Progress progress("collect learned", static_cast<long>(settings.size()) * cfg.collect.episodes);
  for (const Setting& setting : settings) {
    const uint64_t run_seed = setting_run_seed(cfg.collect.seed, setting);
    std::vector<EpisodeJob> jobs;
    for (int i = 0; i < cfg.collect.episodes; ++i) {
      if (!writer.has(episode_name(setting, i))) {
        jobs.push_back({episode_seed(SeedPurpose::Collect, run_seed, i), i});
        continue;
      }
      ++summary.skipped;
      progress.tick();
    }
    const TeamSpec team = parse_team(cfg.collect.policy, cfg.collect.team, setting, cfg);
    // Finished episodes are written in job order, whatever order they end in, so
    // the file is the same bytes for the same config.
    std::map<int, EpisodeRecord> finished;
    int next_write = 0;
    play_team_episodes(cfg, team, setting, jobs, {}, horizons, [&](int j, EpisodeRecord& record) {
      finished.emplace(j, std::move(record));
      for (auto it = finished.find(next_write); it != finished.end(); it = finished.find(next_write)) {
        writer.write(it->second);
        ++summary.written;
        summary.successes += it->second.success ? 1 : 0;
        finished.erase(it);
        ++next_write;
        progress.tick();
      }
    });
  }
  progress.finish();
  writer.close();
  return summary;
}

}  // namespace hns
