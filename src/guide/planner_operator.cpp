#include "hns/guide/planner_operator.hpp"

#include <algorithm>
#include <cmath>

namespace hns {

namespace {

// Seed tag of the planner's own noise stream (under the episode seed).
constexpr uint64_t kPlannerDice = 0x504C414E;

// A point inside the arena, a seeker's radius clear of the walls.
Vec2 inside(const World& w, const Vec2& p) {
  const double limit = w.scene().half_size - 2 * w.config().agents.radius;
  return p.cwiseMax(-limit).cwiseMin(limit);
}

Vec2 rotate(const Vec2& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// The direction a hider flees: along its predicted path, else away from the nearest seeker.
Vec2 escape_direction(const World& w, int h, const std::vector<std::vector<Vec2>>& path) {
  const Vec2 now = w.hiders()[h].pose.position;
  const size_t ahead = std::min<size_t>(path.size(), 5);
  if (ahead > 0 && (path[ahead - 1][h] - now).norm() > 0.5) return (path[ahead - 1][h] - now).normalized();
  Vec2 nearest = w.seekers()[0].pose.position;
  for (const Agent& s : w.seekers())
    if ((s.pose.position - now).norm() < (nearest - now).norm()) nearest = s.pose.position;
  const Vec2 away = now - nearest;
  return away.norm() > 1e-6 ? away.normalized() : Vec2(1, 0);
}

}  // namespace

PlannerOperator::PlannerOperator(Episode& episode, const GuideConfig& cfg, const ObservationConfig& view)
    : cfg_(cfg), view_(view), team_view_(cfg.planner_view == PlannerView::Team), session_(episode) {}

// planner_view team: every hider a seeker sees now (in its view square, and in its
// sight with reveal: line_of_sight) is remembered where it is.
void PlannerOperator::remember_hiders(const World& world) {
  last_seen_.resize(world.hiders().size());
  const bool sight = view_.reveal == Reveal::LineOfSight;
  for (size_t h = 0; h < world.hiders().size(); ++h) {
    const Agent& hider = world.hiders()[h];
    if (!hider.alive) continue;
    for (const Agent& s : world.seekers()) {
      const Vec2 d = hider.pose.position - s.pose.position;
      if (std::abs(d.x()) > view_.view_half || std::abs(d.y()) > view_.view_half) continue;
      if (sight && !world.scene().visible(s.pose.position, hider.pose.position)) continue;
      last_seen_[h] = hider.pose.position;
      break;
    }
  }
}

// What the present looks like to the operator: the view of reaction_delay ago,
// played forward with the controls it knows (its own click; the rest by heuristic).
std::unique_ptr<World> PlannerOperator::predict_present(const Episode& episode, TeamController& team) const {
  // The newest view at least reaction_delay old (the oldest one early on).
  const int now = episode.decision_step(), delay = delay_steps(episode.world());
  auto then_it = seen_.begin();
  for (auto it = seen_.begin(); it != seen_.end(); ++it)
    if (it->step <= now - delay) then_it = it;
  const Seen& then = *then_it;
  const size_t back = static_cast<size_t>(now - then.step);
  std::unique_ptr<World> world =
      team_view_ ? then.world->clone_known(next_dice(episode.world()), then.known) : then.world->clone(next_dice(episode.world()));
  team = then.team;
  team.release_all();
  if (controlled_ >= 0 && session_.human_controlled(controlled_))
    team.command(*world, controlled_, commanded_, ControllerKind::Human);
  team.advance(*world, static_cast<int>(back) * world->config().time.decision_every);
  return world;
}

// Plays `planner_horizon` seconds from `present` with one candidate applied and
// scores the end; `hider_path` (if given) gets every hider's position per decision step.
double PlannerOperator::simulate(const World& present, TeamController team, int seeker, const Vec2* target,
                                 bool release, std::vector<std::vector<Vec2>>* hider_path) const {
  std::unique_ptr<World> world = present.clone(next_dice(present));
  if (release) team.release_all();
  if (target) {
    team.release_all();  // one seeker under control at a time
    team.command(*world, seeker, *target, ControllerKind::Human);
  }
  const int every = world->config().time.decision_every;
  const int steps = static_cast<int>(std::lround(cfg_.planner_horizon / (every * world->dt())));
  for (int k = 0; k < steps && !world->done(); ++k) {
    team.advance(*world, every);
    if (hider_path) {
      std::vector<Vec2> at;
      for (const Agent& a : world->hiders()) at.push_back(a.pose.position);
      hider_path->push_back(std::move(at));
    }
  }
  return score(present, *world);
}

// Captures count most, earlier ones more; a hider still free costs its distance to
// the nearest seeker (closing in is progress the horizon may not yet show).
double PlannerOperator::score(const World& start, const World& end) const {
  double value = 0.0;
  for (size_t h = 0; h < end.hiders().size(); ++h) {
    if (!start.hiders()[h].alive) continue;
    const Agent& hider = end.hiders()[h];
    if (!hider.alive) {
      value += 1.0 + 0.5 * std::max(0.0, 1.0 - (hider.caught_at - start.time()) / cfg_.planner_horizon);
      continue;
    }
    double nearest = 1e9;
    for (const Agent& s : end.seekers()) nearest = std::min(nearest, (s.pose.position - hider.pose.position).norm());
    value -= cfg_.planner_distance_weight * std::min(nearest, 20.0) / 20.0;
  }
  return value;
}

PlannerOperator::Plan PlannerOperator::plan(const Episode& episode) {
  TeamController team(episode.team());
  const std::unique_ptr<World> present = predict_present(episode, team);
  Plan keep;
  std::vector<std::vector<Vec2>> path;
  keep.score = simulate(*present, team, -1, nullptr, false, &path);
  Plan best = keep;
  const bool controlling = controlled_ >= 0 && session_.human_controlled(controlled_);
  Plan back{controlled_, true, {0, 0}, -1e9};
  if (controlling) back.score = simulate(*present, team, -1, nullptr, true, nullptr);

  // Candidate destinations per free hider: where it will be along its escape,
  // beside its escape line (closing its free directions), and the hider itself.
  std::vector<Vec2> targets;
  for (size_t h = 0; h < present->hiders().size(); ++h) {
    if (!present->hiders()[h].alive) continue;
    const Vec2 now = present->hiders()[h].pose.position;
    targets.push_back(now);
    for (int j = 1; j <= cfg_.planner_intercepts && !path.empty(); ++j) {
      const size_t k = std::min(path.size() - 1, static_cast<size_t>(j * path.size() / cfg_.planner_intercepts) - 1);
      targets.push_back(inside(*present, path[k][h]));
    }
    if (cfg_.planner_flank > 0) {
      const Vec2 escape = escape_direction(*present, static_cast<int>(h), path);
      for (double side : {-1.0, 1.0})
        targets.push_back(inside(*present, now + rotate(escape, side * kPi / 3) * cfg_.planner_flank));
    }
  }
  const int S = static_cast<int>(present->seekers().size());
  for (int s = 0; s < S; ++s)
    for (const Vec2& t : targets) {
      const double v = simulate(*present, team, s, &t, false, nullptr);
      if (v > best.score) best = {s, false, t, v};
    }
  const double floor = std::max(keep.score, back.score);
  if (best.seeker >= 0 && best.score > floor + cfg_.planner_margin) return best;
  // Not worth a click: hand back when that costs (almost) nothing, else leave it.
  if (controlling && back.score >= keep.score - 0.5 * cfg_.planner_margin) return back;
  return keep;
}

// The noise seed of the next clone: the planner's own stream under the episode seed.
uint64_t PlannerOperator::next_dice(const World& world) const {
  return derive_seed(derive_seed(world.seed(), kPlannerDice), ++dice_);
}

int PlannerOperator::delay_steps(const World& world) const {
  return static_cast<int>(std::lround(cfg_.reaction_delay / (world.config().time.decision_every * world.dt())));
}

// Whether a plan may be made at time t (clicks come only from plans, so the click
// interval holds whenever the planning interval does).
bool PlannerOperator::may_plan(double t) const { return t - last_plan_ >= cfg_.min_click_interval - 1e-9; }

void PlannerOperator::decide(Episode& episode) {
  const World& world = episode.world();
  const int step = episode.decision_step(), delay = delay_steps(world);
  const double dt_decision = world.config().time.decision_every * world.dt();
  // A view is kept only when a plan a reaction delay later may look back to it (the
  // first one always: plans early on start from it): cloning the world every step
  // would cost a Box2D world per decision step for views never used.
  if (team_view_) remember_hiders(world);
  if (seen_.empty() || may_plan(world.time() + delay * dt_decision))
    seen_.push_back({step, world.clone(next_dice(world)), episode.team(), last_seen_});
  // Views older than the one a plan now would use are not needed again.
  while (seen_.size() > 1 && seen_[1].step <= step - delay) seen_.pop_front();
  if (controlled_ >= 0 && !session_.human_controlled(controlled_)) controlled_ = -1;  // it arrived
  const double now = world.time();
  if (!may_plan(now)) return;
  last_plan_ = now;
  const Plan p = plan(episode);
  if (p.hand_back) {
    session_.select(controlled_);
    session_.hand_back();
    controlled_ = -1;
  } else if (p.seeker >= 0) {
    session_.select(p.seeker);
    session_.click(p.target);
    controlled_ = p.seeker;
    commanded_ = episode.team().slots()[p.seeker].waypoint.value_or(p.target);
  }
}

}  // namespace hns
