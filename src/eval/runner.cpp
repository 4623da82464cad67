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
        return play(*episode, decider.get(), extras.stop);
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

// One seeker a policy decides for at this step: its episode and its team's observer.
struct Request {
  Episode* episode;
  const TeamObserver* observer;
  int seeker;
};

// One batched predict() for `requests`, each seeker commanded to its waypoint;
// `batch` is the caller's reused buffer. The one place a policy drives seekers.
void decide_batch(SeekerPolicy& policy, const std::vector<Request>& requests, std::vector<uint8_t>& batch) {
  const size_t stack_bytes = requests[0].observer->stack_bytes();
  batch.resize(requests.size() * stack_bytes);
  std::vector<Vec2> positions;
  positions.reserve(requests.size());
  for (size_t i = 0; i < requests.size(); ++i) {
    requests[i].observer->stack(requests[i].seeker, batch.data() + i * stack_bytes);
    positions.push_back(requests[i].episode->world().seekers()[requests[i].seeker].pose.position);
  }
  const std::vector<Vec2> targets = policy.predict(batch.data(), positions);
  for (size_t i = 0; i < requests.size(); ++i)
    requests[i].episode->team().command(requests[i].episode->world(), requests[i].seeker, targets[i], ControllerKind::Learned);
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
  auto hand_on_finished = [&] {
    for (auto it = finished.find(next_done); it != finished.end(); it = finished.find(next_done)) {
      done(next_done, it->second);
      finished.erase(it);
      ++next_done;
    }
  };
  long decisions = 0;
  std::vector<uint8_t> batch;
  for (;;) {
    bool any = false;
    // A stop ends the episodes in flight (truncated) and starts no more.
    const bool stopping = extras.stop && extras.stop();
    if (stopping) next = total;
    // Observe: every active episode's maps, then one forward pass per policy.
    std::vector<std::vector<Request>> requests(groups.policies.size());
    for (auto& lane : pool) {
      if (lane.job < 0) continue;
      if (stopping) {
        finished.emplace(lane.job, lane.episode->finish()).first->second.truncated = true;
        lane.job = -1;
        continue;
      }
      any = true;
      lane.episode->begin_decision_step();
      lane.observer->observe(state_of(lane.episode->world()));
      for (int s = 0; s < S; ++s)
        if (groups.group[s] >= 0) requests[groups.group[s]].push_back({lane.episode.get(), lane.observer.get(), s});
    }
    if (!any) {
      hand_on_finished();
      break;
    }
    for (size_t g = 0; g < groups.policies.size(); ++g) {
      if (requests[g].empty()) continue;
      decide_batch(*groups.policies[g], requests[g], batch);
      decisions += static_cast<long>(requests[g].size());
    }
    // Act: the decider (an operator) may take over, then the physics steps run.
    for (auto& lane : pool) {
      if (lane.job < 0) continue;
      if (lane.decider) lane.decider->decide(*lane.episode);
      lane.episode->run_decision_step();
      if (!lane.episode->done()) continue;
      finished.emplace(lane.job, lane.episode->finish());
      hand_on_finished();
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
      std::vector<Request> requests;
      for (int s = first; s < S; ++s)
        if (team_.per_seeker[s].get() == policy && episode.team().slots()[s].kind != ControllerKind::Human)
          requests.push_back({&episode, &observer_, s});
      if (!requests.empty()) decide_batch(*policy, requests, stacks_);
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
