#include "hns/guide/session.hpp"

namespace hns {

void GuideSession::select(int seeker) {
  if (seeker >= 0 && seeker < static_cast<int>(episode_.world().seekers().size())) selected_ = seeker;
}

void GuideSession::select_next() { select((selected_ + 1) % static_cast<int>(episode_.world().seekers().size())); }

void GuideSession::click(const Vec2& target) {
  // One seeker at a time: a seeker still under control is handed back first.
  for (int s = 0; s < static_cast<int>(episode_.world().seekers().size()); ++s)
    if (s != selected_ && human_controlled(s)) episode_.team().release(s);
  episode_.team().command(episode_.world(), selected_, target, ControllerKind::Human);
  ++interventions_;
  last_click_ = episode_.world().time();
}

void GuideSession::hand_back() {
  if (human_controlled(selected_)) episode_.team().release(selected_);
  select_next();
}

bool GuideSession::human_controlled(int seeker) const {
  return episode_.team().slots()[seeker].kind == ControllerKind::Human;
}

}  // namespace hns
