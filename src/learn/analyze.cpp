#include "hns/learn/analyze.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "checkpoint.hpp"
#include "hns/data/dataset.hpp"
#include "hns/learn/errors.hpp"
#include "hns/learn/policy.hpp"
#include "hns/learn/samples.hpp"
#include "methods.hpp"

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
    steps.push_back(
        {i, now, waypoint_of(Vec2(label[0], label[1]), now, cfg.train.targets, cfg.train.direction_step), click});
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
    side.step_error_m.push_back((predicted[k] - h.label).norm());
    side.step_agrees.push_back(c >= kCos45 ? 1 : 0);
    side.cos_operator += c;
  }
  // The means from the per-step values the paired change reads.
  const double n = std::max<size_t>(1, steps.size());
  side.error_m = std::accumulate(side.step_error_m.begin(), side.step_error_m.end(), 0.0) / n;
  side.within_45deg = std::accumulate(side.step_agrees.begin(), side.step_agrees.end(), 0.0) / n;
  side.cos_operator /= n;
  return side;
}

// Guided episodes as samples (every step, as fine-tuning loads them), with their
// human-controlled steps; `training_only` keeps the steps of the episodes hns train's
// split trains on.
struct GuidedSet {
  std::vector<EpisodeRecord> records;
  SampleSet set;
  std::vector<HumanStep> steps;
};
GuidedSet load_guided(const std::vector<std::string>& paths, const EpisodeSelection& selection, bool training_only,
                      const Config& cfg) {
  GuidedSet g;
  std::vector<DatasetReader> readers;
  for (const auto& path : paths) readers.emplace_back(path);
  for (const auto& [d, name] : select_episodes(paths, selection)) g.records.push_back(readers[d].read(name));
  g.set = samples_from_records(g.records, cfg, 1.0);
  g.steps = human_steps(g.set, g.records, cfg);
  if (training_only) {
    const std::vector<uint8_t> val =
        validation_mask(static_cast<int>(g.records.size()), cfg.train.val_fraction, cfg.train.seed);
    std::erase_if(g.steps, [&](const HumanStep& h) { return val[g.set.episode[h.sample]] != 0; });
  }
  if (g.steps.empty()) throw TrainError(paths.front() + ": no human-controlled steps (record them with hns guide)");
  return g;
}

// The frozen encoder's features of the steps' samples, [n, features].
torch::Tensor encoder_features(PolicyNet& net, const GuidedSet& g) {
  torch::NoGradGuard no_grad;
  net->eval();
  std::vector<torch::Tensor> parts;
  for (size_t start = 0; start < g.steps.size(); start += 128) {
    std::vector<const uint8_t*> stacks;
    for (size_t k = start; k < std::min(g.steps.size(), start + 128); ++k)
      stacks.push_back(g.set.stack(g.steps[k].sample));
    parts.push_back(net->features(to_input(stacks, g.set.frames * 4, g.set.size, torch::kCPU, false)));
  }
  return torch::cat(parts, 0).to(torch::kFloat64);
}

// Unit directions of the operator's moves, [n, 2].
torch::Tensor operator_directions(const GuidedSet& g) {
  torch::Tensor y = torch::empty({static_cast<int64_t>(g.steps.size()), 2}, torch::kFloat64);
  for (size_t k = 0; k < g.steps.size(); ++k) {
    const Vec2 d = g.steps[k].click - g.steps[k].now;
    const double n = std::max(1e-9, d.norm());
    y[k][0] = d.x() / n;
    y[k][1] = d.y() / n;
  }
  return y;
}

double probe_agreement(const torch::Tensor& predicted, const GuidedSet& g) {
  double agree = 0;
  for (size_t k = 0; k < g.steps.size(); ++k) {
    const Vec2 p(predicted[k][0].item<double>(), predicted[k][1].item<double>());
    agree += cosine(p, g.steps[k].click - g.steps[k].now) >= kCos45 ? 1 : 0;
  }
  return agree / static_cast<double>(g.steps.size());
}

// Ridge regression from standardised features (and a bias) to the operator's move
// direction, fitted on `fit`, its agreement on `fit` and on `held_out`.
GuidanceProbe linear_probe(const std::string& encoder_policy, const GuidedSet& fit, const GuidedSet& held_out) {
  CheckpointMeta meta;
  PolicyNet net = load_checkpoint(policy_file(encoder_policy), &meta);
  if (net->kind != NetKind::Single)
    throw TrainError(encoder_policy + ": the probe reads a single encoder's features (IL, IL-Long, PE-T), not " +
                     meta.stage);
  const torch::Tensor xf = encoder_features(net, fit), xh = encoder_features(net, held_out);
  const torch::Tensor mean = xf.mean(0), scale = xf.std(0).clamp_min(1e-6);
  auto design = [&](const torch::Tensor& x) {
    return torch::cat({(x - mean) / scale, torch::ones({x.size(0), 1}, torch::kFloat64)}, 1);
  };
  const torch::Tensor a = design(xf), b = design(xh);
  const double ridge = 0.01 * static_cast<double>(a.size(0));
  const torch::Tensor w = torch::linalg::solve(a.t().mm(a) + ridge * torch::eye(a.size(1), torch::kFloat64),
                                               a.t().mm(operator_directions(fit)), true);
  GuidanceProbe p;
  p.features = static_cast<int>(xf.size(1));
  p.fit_within_45deg = probe_agreement(a.mm(w), fit);
  p.held_out_within_45deg = probe_agreement(b.mm(w), held_out);
  return p;
}

// The fine-tuning stage's epoch checkpoints of a run (train.keep_epochs), in order.
std::vector<std::pair<int, std::string>> epoch_checkpoints(const std::string& run) {
  std::vector<std::pair<int, std::string>> found;
  const std::filesystem::path dir = std::filesystem::path(run) / "stages" / "ft";
  if (std::filesystem::is_directory(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("epoch_", 0) == 0 && entry.path().extension() == ".pt")
        found.emplace_back(std::stoi(name.substr(6)), entry.path().string());
    }
  if (found.empty()) throw TrainError(run + ": no stages/ft/epoch_N.pt (fine-tune with train.keep_epochs=true)");
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace

// The cluster-robust (sandwich) variance of a mean: the residuals summed within each
// cluster, squared, with the small-sample factor G / (G - 1); 1.96 of its root.
PairedChange paired_change(const std::vector<double>& before, const std::vector<double>& after,
                           const std::vector<int>& cluster) {
  PairedChange c;
  const size_t n = before.size();
  if (n == 0 || after.size() != n || cluster.size() != n) return c;
  for (size_t i = 0; i < n; ++i) c.mean += after[i] - before[i];
  c.mean /= static_cast<double>(n);
  std::map<int, double> residual;
  for (size_t i = 0; i < n; ++i) residual[cluster[i]] += after[i] - before[i] - c.mean;
  c.clusters = static_cast<int>(residual.size());
  if (c.clusters < 2) {
    c.ci95 = std::numeric_limits<double>::infinity();
    return c;
  }
  double sum = 0;
  for (const auto& [id, r] : residual) sum += r * r;
  const double g = c.clusters;
  c.ci95 = 1.96 * std::sqrt(g / (g - 1) * sum) / static_cast<double>(n);
  return c;
}

GuidanceReport analyze_guidance(const GuidanceRequest& q, const Config& cfg) {
  const GuidedSet held_out = load_guided(q.held_out, {}, false, cfg);
  GuidanceReport r;
  r.episodes = static_cast<int>(held_out.records.size());
  r.steps = static_cast<long>(held_out.set.size_n());
  r.human_samples = static_cast<long>(held_out.steps.size());
  for (const HumanStep& h : held_out.steps)
    r.label_within_45deg += cosine(h.label - h.now, h.click - h.now) >= kCos45 ? 1 : 0;
  r.label_within_45deg /= static_cast<double>(held_out.steps.size());
  r.before = measure(q.before, held_out.set, held_out.steps, cfg);
  r.after = measure(q.after, held_out.set, held_out.steps, cfg);
  std::vector<int> episode_of;
  for (const HumanStep& h : held_out.steps) episode_of.push_back(held_out.set.episode[h.sample]);
  r.agreement_change = paired_change(r.before.step_agrees, r.after.step_agrees, episode_of);
  r.error_change = paired_change(r.before.step_error_m, r.after.step_error_m, episode_of);
  if (q.fit.empty()) {
    if (!q.course.empty()) throw TrainError("--course needs --fit (the D_human it was fine-tuned on)");
    return r;
  }
  const GuidedSet fit = load_guided(q.fit, {cfg.train.guidance_fraction, cfg.train.guidance_minutes}, true, cfg);
  r.fit_samples = static_cast<long>(fit.steps.size());
  r.fit_before = measure(q.before, fit.set, fit.steps, cfg);
  r.fit_after = measure(q.after, fit.set, fit.steps, cfg);
  r.probe = linear_probe(q.before, fit, held_out);
  if (!q.course.empty())
    for (const auto& [epoch, path] : epoch_checkpoints(q.course))
      r.course.push_back(
          {epoch, measure(path, fit.set, fit.steps, cfg), measure(path, held_out.set, held_out.steps, cfg)});
  return r;
}

}  // namespace hns
