#include "hns/learn/analyze.hpp"

#include <cmath>
#include <numeric>
#include <set>

#include "hns/learn/policy.hpp"
#include "hns/learn/samples.hpp"

namespace hns {

namespace {

double cosine(const Vec2& a, const Vec2& b) {
  const double n = a.norm() * b.norm();
  return n > 1e-9 ? a.dot(b) / n : 0.0;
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
  const bool il = policy->method() == "il" || policy->method() == "il-ft";
  TargetReport r;
  std::set<int> episodes;
  std::vector<uint8_t> stacks;
  const size_t batch = 128;
  for (size_t start = 0; start < pool.size(); start += batch) {
    const size_t n = std::min(batch, pool.size() - start);
    stacks.resize(n * set.stack_bytes);
    std::vector<Vec2> now(n);
    for (size_t k = 0; k < n; ++k) {
      const size_t i = pool[start + k];
      std::copy(set.stack(i), set.stack(i) + set.stack_bytes, stacks.data() + k * set.stack_bytes);
      now[k] = Vec2(set.motion[i][0], set.motion[i][1]);
    }
    const std::vector<Vec2> predicted = policy->predict(stacks.data(), now);
    for (size_t k = 0; k < n; ++k) {
      const size_t i = pool[start + k];
      const float* label = il ? set.targets[i].own_il : set.targets[i].own_long;
      const Vec2 truth = waypoint_of(Vec2(label[0], label[1]), now[k], cfg.train.targets, cfg.train.direction_step);
      const Vec2 past_motion = now[k] - Vec2(set.motion[i][2], set.motion[i][3]);
      const Vec2 move = predicted[k] - now[k], true_move = truth - now[k];
      r.error_m += (predicted[k] - truth).norm();
      r.mse_per_coordinate += (predicted[k] - truth).squaredNorm() / 2;
      r.cos_true += cosine(move, true_move);
      r.within_90deg += move.dot(true_move) > 0 ? 1 : 0;
      r.cos_past += cosine(move, past_motion);
      r.cos_true_past += cosine(true_move, past_motion);
      episodes.insert(set.episode[i]);
    }
    r.samples += static_cast<long>(n);
  }
  const double n = std::max<long>(1, r.samples);
  for (double* v : {&r.error_m, &r.mse_per_coordinate, &r.cos_true, &r.within_90deg, &r.cos_past, &r.cos_true_past})
    *v /= n;
  r.episodes = static_cast<int>(episodes.size());
  return r;
}

}  // namespace hns
