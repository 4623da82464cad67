#include "hns/guide/view.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hns/render/seeker_maps.hpp"

namespace hns {

struct GuideView::Impl {
  Config cfg;
  std::unique_ptr<SceneRenderer> maps_renderer, god;
  std::unique_ptr<SeekerMaps> maps;
};


GuideView::GuideView(const Config& cfg)
    : impl_(std::make_unique<Impl>()), controls_(GuideControls::of(cfg)) {
  impl_->cfg = cfg;
  impl_->maps_renderer = std::make_unique<SceneRenderer>(cfg.sim, cfg.observation.size);
  impl_->god = std::make_unique<SceneRenderer>(cfg.sim, controls_.image_size());
  impl_->maps = std::make_unique<SeekerMaps>(cfg.sim, cfg.observation, *impl_->maps_renderer);
}

GuideView::~GuideView() = default;

void GuideView::begin_episode(const Episode& episode) {
  impl_->maps->begin_episode(episode.world().map().obstacles, static_cast<int>(episode.world().seekers().size()));
  impl_->god->set_obstacles(episode.world().map().obstacles);
}

void GuideView::update(const Episode& episode) { impl_->maps->update(state_of(episode.world())); }

cv::Mat GuideView::image(const Episode& episode, const GuideSession& session) const {
  const int size = image_size();
  cv::Mat rgba;
  if (controls_.full_view()) {
    rgba = cv::Mat(size, size, CV_8UC4, const_cast<uint8_t*>(impl_->god->draw_all(state_of(episode.world())).data()))
               .clone();
  } else {
    const auto& obs = impl_->maps->observation(session.selected());
    const int small_size = impl_->maps->size();
    cv::Mat small(small_size, small_size, CV_8UC4, const_cast<uint8_t*>(obs.data()));
    cv::resize(small, rgba, cv::Size(size, size), 0, 0, cv::INTER_NEAREST);
  }
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  // The selected seeker, tinted orange on the operator's screen only, and its waypoint.
  const auto at = [&](const Vec2& w) {
    const auto [x, y] = controls_.to_view(w);
    return cv::Point(x, y);
  };
  const double px_per_m = size / (2 * impl_->maps_renderer->pixels().extent);
  const Vec2 selected = episode.world().seekers()[session.selected()].pose.position;
  cv::circle(bgr, at(selected), int(std::ceil(impl_->cfg.sim.agents.radius * px_per_m)) + 2, cv::Scalar(0, 140, 255),
             -1);
  const auto& slot = episode.team().slots()[session.selected()];
  if (slot.kind == ControllerKind::Human && slot.waypoint)
    cv::drawMarker(bgr, at(*slot.waypoint), cv::Scalar(0, 140, 255), cv::MARKER_CROSS, 16, 2);
  return bgr;
}

std::string GuideView::status(const Episode& episode, const GuideSession& session) const {
  char line[256];
  const double left = impl_->cfg.sim.time.episode_seconds - episode.world().time();
  std::snprintf(line, sizeof line, "%5.1f s left | hiders %d | seeker %d %s%s", left, episode.world().hiders_left(),
                session.selected() + 1, session.human_controlled(session.selected()) ? "HUMAN" : "own policy",
                controls_.paused() ? " | PAUSED" : "");
  return line;
}

}  // namespace hns
