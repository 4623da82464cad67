#include "hns/eval/runner.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <stdexcept>

#include "hns/render/observer.hpp"
#include "hns/util/parallel.hpp"

namespace hns {

namespace {

std::unique_ptr<Episode> start_episode(const Config& cfg, const Setting& setting, const EpisodeJob& job,
                                       const EpisodeExtras& extras) {
  auto episode = std::make_unique<Episode>(cfg.sim, setting, job.seed, job.index);
  if (!extras.rollout_horizons.empty()) episode->label_rollouts(extras.rollout_horizons);
  return episode;
}

// No learned seeker: each episode alone, on the run's worker threads.
void run_on_threads(const Config& cfg, const Setting& setting, const std::vector<EpisodeJob>& jobs,
                    const EpisodeExtras& extras, const EpisodeDone& done) {
  std::vector<int> items(jobs.size());
  for (size_t j = 0; j < jobs.size(); ++j) items[j] = static_cast<int>(j);
  parallel_ordered<EpisodeRecord>(
      items, cfg.run.jobs,
      [&](int j) {
        const std::unique_ptr<Episode> episode = start_episode(cfg, setting, jobs[j], extras);
        const std::unique_ptr<Decider> decider = extras.decider ? extras.decider(*episode) : nullptr;
        return play(*episode, decider.get());
      },
      done);
}

// Each seeker's policy group (-1: its own heuristic) and the distinct policies.
struct PolicyGroups {
  std::vector<std::shared_ptr<SeekerPolicy>> policies;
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

// One episode in flight in the lockstep pool, with its own observer.
struct Lane {
  int job = -1;
  std::unique_ptr<Episode> episode;
  std::unique_ptr<TeamObserver> observer;
  std::unique_ptr<Decider> decider;
};

// Learned seekers: the episodes in lockstep, one batched predict() per policy and
// decision step. The jobs share one pool of lanes, so batches stay full until the
// last episodes.
long run_in_lockstep(const Config& cfg, const TeamSpec& team, const Setting& setting, const std::vector<EpisodeJob>& jobs,
                     const EpisodeExtras& extras, const EpisodeDone& done) {
  const int S = setting.seekers;
  const PolicyGroups groups = group_policies(team);
  const int lanes = 128;  // enough for batches the network runs efficiently
  const int total = static_cast<int>(jobs.size());
  std::vector<Lane> pool(std::min(lanes, total));
  int next = 0;
  auto start = [&](Lane& lane) {
    if (next >= total) {
      lane.job = -1;
      return;
    }
    lane.job = next++;
    lane.episode = start_episode(cfg, setting, jobs[lane.job], extras);
    if (!lane.observer) lane.observer = std::make_unique<TeamObserver>(cfg.sim, cfg.observation);
    lane.observer->begin_episode(lane.episode->world().map().obstacles, S);
    lane.decider = extras.decider ? extras.decider(*lane.episode) : nullptr;
  };
  for (auto& lane : pool) start(lane);
  // Finished episodes wait here until every earlier job has been handed on.
  std::map<int, EpisodeRecord> finished;
  int next_done = 0;
  long decisions = 0;
  std::vector<uint8_t> batch;
  for (;;) {
    bool any = false;
    // Observe: every active episode's maps, then one forward pass per policy.
    std::vector<std::vector<std::pair<Lane*, int>>> requests(groups.policies.size());
    for (auto& lane : pool) {
      if (lane.job < 0) continue;
      any = true;
      lane.episode->begin_decision_step();
      lane.observer->observe(state_of(lane.episode->world()));
      for (int s = 0; s < S; ++s)
        if (groups.group[s] >= 0) requests[groups.group[s]].emplace_back(&lane, s);
    }
    if (!any) break;
    for (size_t g = 0; g < groups.policies.size(); ++g) {
      if (requests[g].empty()) continue;
      const size_t stack_bytes = requests[g][0].first->observer->stack_bytes();
      batch.resize(requests[g].size() * stack_bytes);
      std::vector<Vec2> positions;
      for (size_t i = 0; i < requests[g].size(); ++i) {
        const auto [lane, s] = requests[g][i];
        lane->observer->stack(s, batch.data() + i * stack_bytes);
        positions.push_back(lane->episode->world().seekers()[s].pose.position);
      }
      const auto targets = groups.policies[g]->predict(batch.data(), positions);
      for (size_t i = 0; i < requests[g].size(); ++i) {
        Lane& lane = *requests[g][i].first;
        lane.episode->team().command(lane.episode->world(), requests[g][i].second, targets[i], ControllerKind::Learned);
      }
      decisions += static_cast<long>(requests[g].size());
    }
    // Act: the decider (an operator) may take over, then the physics steps run.
    for (auto& lane : pool) {
      if (lane.job < 0) continue;
      if (lane.decider) lane.decider->decide(*lane.episode);
      lane.episode->run_decision_step();
      if (!lane.episode->done()) continue;
      finished.emplace(lane.job, lane.episode->finish());
      for (auto it = finished.find(next_done); it != finished.end(); it = finished.find(next_done)) {
        done(next_done, it->second);
        finished.erase(it);
        ++next_done;
      }
      start(lane);
    }
  }
  return decisions;
}

class PolicyTeammates : public Decider {
 public:
  PolicyTeammates(const Config& cfg, const TeamSpec& team, Episode& episode)
      : team_(team), observer_(cfg.sim, cfg.observation) {
    observer_.begin_episode(episode.world().map().obstacles, static_cast<int>(episode.world().seekers().size()));
  }
  void decide(Episode& episode) override {
    observer_.observe(state_of(episode.world()));
    const int S = observer_.seekers();
    // One forward pass per policy for all the seekers it drives at this step.
    std::vector<SeekerPolicy*> done;
    for (int first = 0; first < S; ++first) {
      SeekerPolicy* policy = team_.per_seeker[first].get();
      if (!policy || std::find(done.begin(), done.end(), policy) != done.end()) continue;
      done.push_back(policy);
      std::vector<int> seekers;
      std::vector<Vec2> positions;
      for (int s = first; s < S; ++s) {
        if (team_.per_seeker[s].get() != policy || episode.team().slots()[s].kind == ControllerKind::Human) continue;
        seekers.push_back(s);
        positions.push_back(episode.world().seekers()[s].pose.position);
      }
      if (seekers.empty()) continue;
      const size_t bytes = observer_.stack_bytes();
      stacks_.resize(seekers.size() * bytes);
      for (size_t i = 0; i < seekers.size(); ++i) observer_.stack(seekers[i], stacks_.data() + i * bytes);
      const std::vector<Vec2> targets = policy->predict(stacks_.data(), positions);
      for (size_t i = 0; i < seekers.size(); ++i)
        episode.team().command(episode.world(), seekers[i], targets[i], ControllerKind::Learned);
    }
  }

 private:
  TeamSpec team_;
  TeamObserver observer_;
  std::vector<uint8_t> stacks_;
};

}  // namespace

long run_episodes(const Config& cfg, const TeamSpec& team, const Setting& setting, const std::vector<EpisodeJob>& jobs,
                  const EpisodeExtras& extras, const EpisodeDone& done) {
  if (static_cast<int>(team.per_seeker.size()) != setting.seekers)
    throw std::invalid_argument("team '" + team.label + "' has " + std::to_string(team.per_seeker.size()) +
                                " seekers, setting " + setting.name() + " has " + std::to_string(setting.seekers));
  if (jobs.empty()) return 0;
  if (!team.learned()) {
    run_on_threads(cfg, setting, jobs, extras, done);
    return 0;
  }
  return run_in_lockstep(cfg, team, setting, jobs, extras, done);
}

DeciderFactory policy_teammates(const Config& cfg, const TeamSpec& team) {
  return [cfg, team](Episode& episode) -> std::unique_ptr<Decider> {
    return std::make_unique<PolicyTeammates>(cfg, team, episode);
  };
}

}  // namespace hns
