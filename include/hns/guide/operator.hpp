#pragma once
// The headless operators that stand in for a person in `hns guide` and in
// `hns eval --operator`: each acts only through its GuideSession (select, click,
// hand back), on the state it saw a reaction delay ago.
//
// scripted: one hand-written play (cut a chased hider off ahead of its escape).
// planner:  the expert, which scores candidate clicks by simulating the next
//           seconds of a cloned world (guide/planner_operator.hpp).
#include <memory>

#include "hns/config/config.hpp"
#include "hns/policy/episode.hpp"
#include "hns/guide/session.hpp"

namespace hns {

class Operator : public Decider {
 public:
  virtual const GuideSession& session() const = 0;
};

// The operator guide.operator names (scripted or planner) for one episode.
// `view`: the seekers' observation (the planner's team view reads its view square).
std::unique_ptr<Operator> make_operator(Episode& episode, const GuideConfig& cfg, const ObservationConfig& view = {});

// A DeciderFactory that gives every episode that operator.
DeciderFactory operator_factory(const GuideConfig& cfg, const ObservationConfig& view = {});

// Whether guide.operator is one that plays without a person.
inline bool headless_operator(OperatorKind kind) {
  return kind == OperatorKind::Scripted || kind == OperatorKind::Planner;
}

}  // namespace hns
