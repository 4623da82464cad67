#include "hns/guide/window.hpp"

#include <chrono>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "hns/guide/record.hpp"
#include "hns/render/seeker_maps.hpp"

namespace hns {

namespace {
constexpr int kStatusBand = 28;
struct Click {
  int button;  // 0 left, 1 right
  cv::Point at;
};
}  // namespace

struct GuideWindow::Impl {
  Config cfg;
  std::string title;
  std::unique_ptr<SceneRenderer> maps_renderer, god;
  std::unique_ptr<SeekerMaps> maps;
  std::vector<Click> clicks;
  bool full_view = false, paused = false;
  int image_size = 0;

  static void on_mouse(int event, int x, int y, int, void* user) {
    auto* self = static_cast<Impl*>(user);
    if (event == cv::EVENT_LBUTTONDOWN) self->clicks.push_back({0, {x, y}});
    if (event == cv::EVENT_RBUTTONDOWN) self->clicks.push_back({1, {x, y}});
  }

  // Window pixel -> world metres (both views show the whole arena).
  Vec2 to_world(cv::Point p) const {
    const double extent = maps_renderer->pixels().extent;
    return {-extent + (p.x + 0.5) / image_size * 2 * extent, extent - (p.y + 0.5) / image_size * 2 * extent};
  }
  cv::Point to_window(const Vec2& w) const {
    const double extent = maps_renderer->pixels().extent;
    return {int((w.x() + extent) / (2 * extent) * image_size), int((extent - w.y()) / (2 * extent) * image_size)};
  }

  cv::Mat frame(const Episode& episode, const GuideSession& session) {
    const StepState state = state_of(episode.world());
    cv::Mat rgba;
    if (full_view) {
      rgba = cv::Mat(image_size, image_size, CV_8UC4, const_cast<uint8_t*>(god->draw_all(state).data())).clone();
    } else {
      const auto& obs = maps->observation(session.selected());
      cv::Mat small(maps->size(), maps->size(), CV_8UC4, const_cast<uint8_t*>(obs.data()));
      cv::resize(small, rgba, cv::Size(image_size, image_size), 0, 0, cv::INTER_NEAREST);
    }
    cv::Mat bgr;
    cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
    // The selected seeker, tinted orange on the operator's screen only.
    const double px_per_m = image_size / (2 * maps_renderer->pixels().extent);
    const Vec2 sel = episode.world().seekers()[session.selected()].pose.position;
    cv::circle(bgr, to_window(sel), int(std::ceil(cfg.sim.agents.radius * px_per_m)) + 2, cv::Scalar(0, 140, 255), -1);
    const auto& slot = episode.team().slots()[session.selected()];
    if (slot.kind == ControllerKind::Human && slot.waypoint)
      cv::drawMarker(bgr, to_window(*slot.waypoint), cv::Scalar(0, 140, 255), cv::MARKER_CROSS, 16, 2);
    // Status line.
    cv::Mat out(image_size + kStatusBand, image_size, CV_8UC3, cv::Scalar(30, 30, 30));
    bgr.copyTo(out(cv::Rect(0, 0, image_size, image_size)));
    char status[256];
    const double left = cfg.sim.time.episode_seconds - episode.world().time();
    std::snprintf(status, sizeof status, "%5.1f s left | hiders %d | seeker %d %s%s", left, episode.world().hiders_left(),
                  session.selected() + 1, session.human_controlled(session.selected()) ? "HUMAN" : "own policy",
                  paused ? " | PAUSED" : "");
    cv::putText(out, status, {8, image_size + 19}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(235, 235, 235), 1);
    return out;
  }

  // Handles queued input; returns false on quit.
  bool handle_input(GuideSession& session, int key) {
    if (key == 27 || key == 'q') return false;
    if (key >= '1' && key <= '8') session.select(key - '1');
    if (key == 9 || key == 'n') session.select_next();
    if (key == 'f') full_view = !full_view;
    if (key == ' ') paused = !paused;
    for (const Click& c : clicks) {
      if (c.at.y >= image_size) continue;  // the status band
      if (c.button == 0) session.click(to_world(c.at));
      if (c.button == 1) session.hand_back();
    }
    clicks.clear();
    return cv::getWindowProperty(title, cv::WND_PROP_VISIBLE) >= 1;
  }
};

GuideWindow::GuideWindow(const Config& cfg, const std::string& title) : impl_(std::make_unique<Impl>()) {
  impl_->cfg = cfg;
  impl_->title = title;
  impl_->image_size = cfg.observation.size * cfg.guide.view_scale;
  impl_->maps_renderer = std::make_unique<SceneRenderer>(cfg.sim, cfg.observation.size);
  impl_->god = std::make_unique<SceneRenderer>(cfg.sim, impl_->image_size);
  impl_->maps = std::make_unique<SeekerMaps>(cfg.sim, cfg.observation, *impl_->maps_renderer);
  // GUI_NORMAL: no Qt toolbar, so window pixels are image pixels.
  cv::namedWindow(title, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  cv::setMouseCallback(title, &Impl::on_mouse, impl_.get());
}

GuideWindow::~GuideWindow() { cv::destroyAllWindows(); }

bool GuideWindow::run_episode(Episode& episode, GuideSession& session, Decider* teammates) {
  using Clock = std::chrono::steady_clock;
  Impl& w = *impl_;
  w.maps->begin_episode(episode.world().map().obstacles, static_cast<int>(episode.world().seekers().size()));
  w.god->set_obstacles(episode.world().map().obstacles);
  const auto step = std::chrono::duration<double>(w.cfg.sim.time.decision_every /
                                                  double(w.cfg.sim.time.physics_hz) / w.cfg.guide.time_scale);
  while (!episode.done()) {
    episode.begin_decision_step();
    w.maps->update(state_of(episode.world()));
    // Show the frame and take input until this decision step's real-time slot ends.
    const auto deadline = Clock::now() + step;
    do {
      cv::imshow(w.title, w.frame(episode, session));
      const int key = cv::waitKey(10);
      if (!w.handle_input(session, key) || guide_stop_requested()) return false;
    } while (Clock::now() < deadline || w.paused);
    if (teammates) teammates->decide(episode);
    episode.run_decision_step();
  }
  return true;
}

}  // namespace hns
