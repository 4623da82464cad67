#include "hns/guide/operator.hpp"

#include <stdexcept>

#include "hns/guide/planner_operator.hpp"
#include "hns/guide/scripted_operator.hpp"

namespace hns {

std::unique_ptr<Operator> make_operator(Episode& episode, const GuideConfig& cfg, const ObservationConfig& view) {
  if (cfg.operator_kind == OperatorKind::Scripted) return std::make_unique<ScriptedOperator>(episode, cfg);
  if (cfg.operator_kind == OperatorKind::Planner) return std::make_unique<PlannerOperator>(episode, cfg, view);
  throw std::invalid_argument("guide.operator '" + choice_name(cfg.operator_kind) +
                              "' is not a headless operator (scripted, planner)");
}

DeciderFactory operator_factory(const GuideConfig& cfg, const ObservationConfig& view) {
  if (!headless_operator(cfg.operator_kind))
    throw std::invalid_argument("guide.operator '" + choice_name(cfg.operator_kind) +
                                "' is not a headless operator (scripted, planner)");
  return [cfg, view](Episode& episode) -> std::unique_ptr<Decider> { return make_operator(episode, cfg, view); };
}

}  // namespace hns
