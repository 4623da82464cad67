#pragma once
// The planner operator: the stand-in for a skilled person at the guide window.
//
// Like a person it sees the full view as it was `reaction_delay` ago, clicks at most
// once per `min_click_interval`, controls one seeker at a time and acts only
// through GuideSession. Unlike the scripted operator it does not follow one play:
// at each chance to click it predicts the present from what it saw (the delay
// played forward with what it knows it commanded), then scores candidate clicks
// by simulating `planner_horizon` seconds of a cloned world each, the hiders
// fleeing by their heuristic and the other seekers by their heuristic (a learned
// teammate is modelled by the heuristic too: its network is not run in the
// clone). Candidates, for every seeker it may take over and every free hider:
// the points where that hider will be on its predicted escape (intercepts ahead
// of it), points beside its escape line that close its free directions against
// walls and obstacles, the hider itself; and, for the seeker it controls, handing
// it back. A click is made only when it beats doing nothing by `planner_margin`,
// so the team plays alone whenever guidance would not help.
//
// guide.planner_view: team (beyond the paper) limits it to what the team has seen:
// it plans on a world where a hider inside a seeker's view square (obs.view_half;
// with reveal: line_of_sight, also in its sight) is where it is, one seen before is
// where it was last seen, and one never seen is not there.
//
// Deterministic: the clones' noise dice (sim.noise) are the planner's own stream,
// derived from the episode seed and the decision step, never the game's.
#include <deque>
#include <memory>

#include "hns/guide/operator.hpp"

namespace hns {

class PlannerOperator : public Operator {
 public:
  PlannerOperator(Episode& episode, const GuideConfig& cfg, const ObservationConfig& view = {});
  void decide(Episode& episode) override;
  const GuideSession& session() const override { return session_; }

  // A candidate click and what its simulated future scored.
  struct Plan {
    int seeker = -1;         // -1: do nothing; else take this seeker over
    bool hand_back = false;  // hand the controlled seeker back
    Vec2 target{0, 0};
    double score = 0.0;
  };
  // The best plan from the current view (public for tests and the bench).
  Plan plan(const Episode& episode);

 private:
  struct Seen {
    int step;  // the decision step it was seen at
    std::unique_ptr<World> world;
    TeamController team;
    std::vector<std::optional<Vec2>> known;  // planner_view team: what the team knew of each hider then
  };
  void remember_hiders(const World& world);
  uint64_t next_dice(const World& world) const;
  int delay_steps(const World& world) const;
  bool may_plan(double t) const;
  std::unique_ptr<World> predict_present(const Episode& episode, TeamController& team) const;
  double simulate(const World& present, TeamController team, int seeker, const Vec2* target, bool release,
                  std::vector<std::vector<Vec2>>* hider_path) const;
  double score(const World& start, const World& end) const;

  GuideConfig cfg_;
  ObservationConfig view_;
  bool team_view_ = false;
  std::vector<std::optional<Vec2>> last_seen_;  // each hider where the team last saw it
  GuideSession session_;
  std::deque<Seen> seen_;  // what it saw at the decision steps a plan may use, newest last
  int controlled_ = -1;    // the seeker it commanded and has not handed back
  Vec2 commanded_{0, 0};
  double last_plan_ = -1e9;    // s, when it last planned
  mutable uint64_t dice_ = 0;  // clones made: each gets its own noise stream
};

}  // namespace hns
