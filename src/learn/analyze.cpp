#include "hns/learn/analyze.hpp"

#include "methods.hpp"

#include <cmath>
#include <numeric>
#include <set>

#include "hns/data/dataset.hpp"
#include "hns/learn/policy.hpp"
#include "hns/learn/samples.hpp"

namespace hns {

namespace {

double cosine(const Vec2& a, const Vec2& b) {
  const double n = a.norm() * b.norm();
  return n > 1e-9 ? a.dot(b) / n : 0.0;
}

// The policy's waypoints for the samples `pool` of a set, in batches of 128, each
// from the seeker's own position at its step.
std::vector<Vec2> predict_pool(LearnedPolicy& policy, const SampleSet& set, const std::vector<size_t>& pool) {
  constexpr size_t kBatch = 128;
  std::vector<Vec2> predicted;
  predicted.reserve(pool.size());
  std::vector<uint8_t> stacks;
  for (size_t start = 0; start < pool.size(); start += kBatch) {
    const size_t n = std::min(kBatch, pool.size() - start);
    stacks.resize(n * set.stack_bytes);
    std::vector<Vec2> now(n);
    for (size_t k = 0; k < n; ++k) {
      const size_t i = pool[start + k];
      std::copy(set.stack(i), set.stack(i) + set.stack_bytes, stacks.data() + k * set.stack_bytes);
      now[k] = Vec2(set.motion[i][0], set.motion[i][1]);
    }
    const std::vector<Vec2> batch = policy.predict(stacks.data(), now);
    predicted.insert(predicted.end(), batch.begin(), batch.end());
  }
  return predicted;
}

}  // namespace

TargetReport analyze_targets(const std::string& policy_path, const std::string& data, const Config& cfg,
                             bool all_episodes) {
  const auto policy = LearnedPolicy::load(policy_path, cfg);
  const SampleSet set = load_samples({data}, cfg, {cfg.train.subset, false});
  const Split split = split_by_episode(set.episode, cfg.train.val_fraction, cfg.train.seed);
  std::vector<size_t> pool = split.val;
  if (all_episodes || pool.empty()) {
    pool.resize(set.size_n());
    std::iota(pool.begin(), pool.end(), 0);
  }
  const bool il = method_def(policy->method()).own_target == Target::OwnIl;
  TargetReport r;
  std::set<int> episodes;
  const std::vector<Vec2> predicted = predict_pool(*policy, set, pool);
  for (size_t k = 0; k < pool.size(); ++k) {
    const size_t i = pool[k];
    const Vec2 now(set.motion[i][0], set.motion[i][1]);
    const float* label = il ? set.targets[i].own_il : set.targets[i].own_long;
    const Vec2 truth = waypoint_of(Vec2(label[0], label[1]), now, cfg.train.targets, cfg.train.direction_step);
    const Vec2 past_motion = now - Vec2(set.motion[i][2], set.motion[i][3]);
    const Vec2 move = predicted[k] - now, true_move = truth - now;
    r.error_m += (predicted[k] - truth).norm();
    r.mse_per_coordinate += (predicted[k] - truth).squaredNorm() / 2;
    r.cos_true += cosine(move, true_move);
    r.within_90deg += move.dot(true_move) > 0 ? 1 : 0;
    r.cos_past += cosine(move, past_motion);
    r.cos_true_past += cosine(true_move, past_motion);
    episodes.insert(set.episode[i]);
  }
  r.samples = static_cast<long>(pool.size());
  const double n = std::max<long>(1, r.samples);
  for (double* v : {&r.error_m, &r.mse_per_coordinate, &r.cos_true, &r.within_90deg, &r.cos_past, &r.cos_true_past})
    *v /= n;
  r.episodes = static_cast<int>(episodes.size());
  return r;
}

namespace {

// Within 45 deg: the cosine of the angle between the moves is at least cos 45.
constexpr double kCos45 = 0.70710678118654752;

struct HumanStep {
  size_t sample;
  Vec2 now, label, click;
};

// Every human-controlled sample of the set with the waypoint its operator clicked.
std::vector<HumanStep> human_steps(const SampleSet& set, const std::vector<EpisodeRecord>& records, const Config& cfg) {
  std::vector<HumanStep> steps;
  for (size_t i = 0; i < set.size_n(); ++i) {
    if (!set.human[i]) continue;
    const EpisodeRecord& r = records[set.episode[i]];
    const size_t at = (static_cast<size_t>(set.step[i]) * r.seekers() + set.seeker[i]) * 2;
    const Vec2 click(r.waypoint[at], r.waypoint[at + 1]);
    if (!std::isfinite(click.x())) continue;
    const Vec2 now(set.motion[i][0], set.motion[i][1]);
    const float* label = set.targets[i].own_long;
    steps.push_back({i, now, waypoint_of(Vec2(label[0], label[1]), now, cfg.train.targets, cfg.train.direction_step), click});
  }
  return steps;
}

GuidanceSide measure(const std::string& policy_path, const SampleSet& set, const std::vector<HumanStep>& steps,
                     const Config& cfg) {
  std::vector<size_t> pool;
  for (const HumanStep& h : steps) pool.push_back(h.sample);
  const std::vector<Vec2> predicted = predict_pool(*LearnedPolicy::load(policy_path, cfg), set, pool);
  GuidanceSide side;
  for (size_t k = 0; k < steps.size(); ++k) {
    const HumanStep& h = steps[k];
    const double c = cosine(predicted[k] - h.now, h.click - h.now);
    side.error_m += (predicted[k] - h.label).norm();
    side.cos_operator += c;
    side.within_45deg += c >= kCos45 ? 1 : 0;
  }
  const double n = std::max<size_t>(1, steps.size());
  side.error_m /= n;
  side.cos_operator /= n;
  side.within_45deg /= n;
  return side;
}

}  // namespace

GuidanceReport analyze_guidance(const std::string& before, const std::string& after,
                                const std::vector<std::string>& data, const Config& cfg) {
  // The records once: the samples are rendered from them, and their clicks read.
  std::vector<EpisodeRecord> records;
  std::vector<DatasetReader> readers;
  for (const auto& path : data) readers.emplace_back(path);
  for (const auto& [d, name] : select_episodes(data, {})) records.push_back(readers[d].read(name));
  const SampleSet set = samples_from_records(records, cfg, 1.0);
  const std::vector<HumanStep> steps = human_steps(set, records, cfg);
  GuidanceReport r;
  r.episodes = static_cast<int>(records.size());
  r.steps = static_cast<long>(set.size_n());
  r.human_samples = static_cast<long>(steps.size());
  if (steps.empty()) throw std::runtime_error("--data: no human-controlled steps (record them with hns guide)");
  for (const HumanStep& h : steps) r.label_within_45deg += cosine(h.label - h.now, h.click - h.now) >= kCos45 ? 1 : 0;
  r.label_within_45deg /= static_cast<double>(steps.size());
  r.before = measure(before, set, steps, cfg);
  r.after = measure(after, set, steps, cfg);
  return r;
}

}  // namespace hns
