#include "hns/env/env.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "hns/eval/collect.hpp"
#include "hns/sim/rng.hpp"
#include "hns/util/parallel.hpp"

namespace hns {

SeekerEnv::SeekerEnv(const Config& cfg, Setting setting, uint64_t seed)
    : cfg_(cfg), setting_(setting), run_seed_(setting_run_seed(seed, setting)) {
  observer_ = std::make_unique<TeamObserver>(cfg_.sim, cfg_.observation);
  reset();
}

SeekerEnv::~SeekerEnv() = default;

uint64_t SeekerEnv::episode_seed() const { return hns::episode_seed(SeedPurpose::Collect, run_seed_, episode_index()); }

void SeekerEnv::reset(std::optional<uint64_t> seed) {
  if (seed) {
    run_seed_ = setting_run_seed(*seed, setting_);
    index_ = 0;
  }
  const int index = index_++;
  episode_ = std::make_unique<Episode>(cfg_.sim, setting_, hns::episode_seed(SeedPurpose::Collect, run_seed_, index), index);
  observer_->begin_episode(episode_->world().map().obstacles, setting_.seekers);
  observe_step();
}

// The maps and stacks of the state the next decision is taken in; recorded
// first, as hns collect records the state before deciding.
void SeekerEnv::observe_step() {
  episode_->begin_decision_step();
  observer_->observe(state_of(episode_->world()));
}

EnvStep SeekerEnv::step(const std::vector<std::optional<Vec2>>& actions) {
  if (static_cast<int>(actions.size()) != setting_.seekers)
    throw std::invalid_argument("step: " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(setting_.seekers) + " seekers");
  if (done()) throw std::logic_error("step: the episode is over; call reset()");
  // A waypoint takes the seeker over as a learned policy would; none hands it back.
  for (int s = 0; s < setting_.seekers; ++s) {
    if (actions[s])
      episode_->team().command(episode_->world(), s, *actions[s], ControllerKind::Learned);
    else
      episode_->team().release(s);
  }
  const int before = episode_->world().hiders_left();
  episode_->run_decision_step();
  EnvStep result;
  result.captures = before - episode_->world().hiders_left();
  result.terminated = episode_->world().all_caught();
  result.truncated = !result.terminated && episode_->world().time_up();
  observe_step();
  return result;
}

void SeekerEnv::observe(uint8_t* out) const {
  for (int s = 0; s < setting_.seekers; ++s) observer_->stack(s, out + s * stack_bytes());
}

std::vector<uint8_t> SeekerEnv::render(int size) {
  // The static layer is drawn once per episode and size.
  if (!god_renderer_ || god_renderer_->pixels().size != size) {
    god_renderer_ = std::make_unique<SceneRenderer>(cfg_.sim, size);
    god_episode_ = -1;
  }
  if (god_episode_ != episode_index()) {
    god_renderer_->set_obstacles(episode_->world().map().obstacles);
    god_episode_ = episode_index();
  }
  const std::vector<uint8_t>& rgba = god_renderer_->draw_all(state_of(episode_->world()));
  std::vector<uint8_t> rgb(static_cast<size_t>(size) * size * 3);
  for (size_t p = 0; p < rgb.size() / 3; ++p)
    for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = rgba[p * 4 + c];
  return rgb;
}

VecEnv::VecEnv(const Config& cfg, Setting setting, int n, uint64_t seed, int threads) {
  if (n < 1) throw std::invalid_argument("VecEnv: n must be at least 1");
  for (int i = 0; i < n; ++i) envs_.push_back(std::make_unique<SeekerEnv>(cfg, setting, derive_seed(seed, i)));
  threads_ = std::max(1, std::min(n, resolve_jobs(threads)));
}

VecEnv::~VecEnv() = default;

// Environment i always runs on worker i % threads, so each OSMesa context is used
// by one thread at a time.
template <class F>
void VecEnv::for_each_env(F&& f) {
  if (threads_ == 1) {
    for (int i = 0; i < size(); ++i) f(i);
    return;
  }
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(threads_);
  for (int w = 0; w < threads_; ++w)
    workers.emplace_back([&, w] {
      try {
        for (int i = w; i < size(); i += threads_) f(i);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  for (auto& t : workers) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

void VecEnv::reset(std::optional<uint64_t> seed) {
  for_each_env([&](int i) {
    envs_[i]->reset(seed ? std::optional<uint64_t>(derive_seed(*seed, i)) : std::nullopt);
  });
}

void VecEnv::observe(uint8_t* obs) const {
  const size_t per_env = envs_.front()->stack_bytes() * envs_.front()->seekers();
  for (int i = 0; i < static_cast<int>(envs_.size()); ++i) envs_[i]->observe(obs + i * per_env);
}

std::vector<EnvStep> VecEnv::step(const float* actions, uint8_t* obs, uint8_t* final_obs) {
  const int S = envs_.front()->seekers();
  const size_t per_env = envs_.front()->stack_bytes() * S;
  std::vector<EnvStep> results(size());
  for_each_env([&](int i) {
    std::vector<std::optional<Vec2>> a(S);
    for (int s = 0; s < S; ++s) {
      const float* xy = actions ? actions + (static_cast<size_t>(i) * S + s) * 2 : nullptr;
      if (xy && !std::isnan(xy[0])) a[s] = Vec2(xy[0], xy[1]);
    }
    results[i] = envs_[i]->step(a);
    if (results[i].terminated || results[i].truncated) {
      if (final_obs) envs_[i]->observe(final_obs + i * per_env);
      envs_[i]->reset();
    }
    if (obs) envs_[i]->observe(obs + i * per_env);
  });
  return results;
}

constexpr int kBenchWarmupSteps = 5;

EnvBenchResult bench_env(const Config& cfg, const Setting& setting, int n, int steps, int threads) {
  VecEnv env(cfg, setting, n, 0, threads);
  const size_t per_env = env.env(0).stack_bytes() * setting.seekers;
  std::vector<uint8_t> obs(per_env * n);
  // Warm-up: first touches of buffers and caches stay out of the timing.
  for (int k = 0; k < kBenchWarmupSteps; ++k) env.step(nullptr, obs.data(), nullptr);
  EnvBenchResult r;
  r.envs = n;
  r.threads = env.threads();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) env.step(nullptr, obs.data(), nullptr);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.agent_steps = static_cast<long>(steps) * n * setting.seekers;
  return r;
}

}  // namespace hns
