#include "hns/guide/window.hpp"

#include <chrono>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "hns/guide/record.hpp"
#include "hns/guide/view.hpp"

namespace hns {

namespace {
constexpr int kStatusBand = 28;
}  // namespace

struct GuideWindow::Impl {
  std::string title;
  std::unique_ptr<GuideView> view;
  std::vector<GuideInput> clicks;
  TimeConfig cfg_time;
  double time_scale = 1;

  static void on_mouse(int event, int x, int y, int, void* user) {
    auto* self = static_cast<Impl*>(user);
    if (event == cv::EVENT_LBUTTONDOWN) self->clicks.push_back({GuideInput::Kind::LeftClick, 0, x, y});
    if (event == cv::EVENT_RBUTTONDOWN) self->clicks.push_back({GuideInput::Kind::RightClick, 0, x, y});
  }

  // The view with its status band below.
  cv::Mat frame(const Episode& episode, const GuideSession& session) const {
    const int size = view->image_size();
    cv::Mat out(size + kStatusBand, size, CV_8UC3, cv::Scalar(30, 30, 30));
    view->image(episode, session).copyTo(out(cv::Rect(0, 0, size, size)));
    cv::putText(out, view->status(episode, session), {8, size + 19}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(235, 235, 235), 1);
    return out;
  }

  // Handles queued input through the controls both the window and the page use
  // (the key first, then the clicks); false on quit.
  bool handle_input(GuideSession& session, int key, int step) {
    bool go_on = true;
    if (key >= 0) go_on = view->controls().apply(session, {GuideInput::Kind::Key, key, 0, 0}, step);
    for (const GuideInput& c : clicks)
      if (go_on) go_on = view->controls().apply(session, c, step);
    clicks.clear();
    return go_on && cv::getWindowProperty(title, cv::WND_PROP_VISIBLE) >= 1;
  }
};

GuideWindow::GuideWindow(const Config& cfg, const std::string& title) : impl_(std::make_unique<Impl>()) {
  impl_->title = title;
  impl_->view = std::make_unique<GuideView>(cfg);
  impl_->cfg_time = cfg.sim.time;
  impl_->time_scale = cfg.guide.time_scale;
  // GUI_NORMAL: no Qt toolbar, so window pixels are image pixels.
  cv::namedWindow(title, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  cv::setMouseCallback(title, &Impl::on_mouse, impl_.get());
}

GuideWindow::~GuideWindow() { cv::destroyAllWindows(); }

std::vector<int32_t> GuideWindow::take_inputs() { return impl_->view->controls().take_log(); }

bool GuideWindow::run_episode(Episode& episode, GuideSession& session, Decider* teammates) {
  using Clock = std::chrono::steady_clock;
  Impl& w = *impl_;
  w.view->begin_episode(episode);
  const auto step =
      std::chrono::duration<double>(w.cfg_time.decision_every / double(w.cfg_time.physics_hz) / w.time_scale);
  while (!episode.done()) {
    episode.begin_decision_step();
    w.view->update(episode);
    // Show the frame and take input until this decision step's real-time slot ends.
    const auto deadline = Clock::now() + step;
    do {
      cv::imshow(w.title, w.frame(episode, session));
      const int key = cv::waitKey(10);
      if (!w.handle_input(session, key, episode.decision_step()) || guide_stop_requested()) return false;
    } while (Clock::now() < deadline || w.view->controls().paused());
    if (teammates) teammates->decide(episode);
    episode.run_decision_step();
  }
  return true;
}

}  // namespace hns
