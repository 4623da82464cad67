#pragma once
// A scripted operator: makes D_human without a person, deterministically.
//
// It reads the full game state as it was `reaction_delay` ago and acts through
// GuideSession alone, within human-like limits (one seeker at a time, clicks at
// least `min_click_interval` apart). Its play is the one a lone heuristic seeker
// never makes: while the nearest seeker chases a hider, send a second seeker to
// cut off the hider's escape ahead of it (closing the gap, or pinning it against
// the wall it flees toward), and hand that seeker back once it is close.
#include <deque>

#include "hns/eval/evaluate.hpp"
#include "hns/guide/operator.hpp"

namespace hns {

class ScriptedOperator : public Operator {
 public:
  ScriptedOperator(Episode& episode, const GuideConfig& cfg);
  void decide(Episode& episode) override;
  const GuideSession& session() const override { return session_; }

 private:
  struct Snapshot {
    double time;
    std::vector<Vec2> seekers, hiders;
    std::vector<bool> alive;
  };
  Snapshot snapshot(const World& w) const;
  const Snapshot& delayed() const;

  GuideConfig cfg_;
  GuideSession session_;
  std::deque<Snapshot> history_;
};

}  // namespace hns
