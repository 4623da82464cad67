#pragma once
// What the operator sees, the same in the window and on the browser page: the
// selected seeker's own map scaled up (or, toggled by f, the full view), the
// selected seeker tinted orange with its clicked waypoint, and a status line.
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "hns/config/config.hpp"
#include "hns/guide/controls.hpp"
#include "hns/policy/episode.hpp"

namespace hns {

class GuideView {
 public:
  explicit GuideView(const Config& cfg);
  ~GuideView();

  GuideControls& controls() { return controls_; }
  const GuideControls& controls() const { return controls_; }
  int image_size() const { return controls_.image_size(); }

  // A new episode: the seekers' memories start black.
  void begin_episode(const Episode& episode);
  // This decision step's maps (call after Episode::begin_decision_step).
  void update(const Episode& episode);
  // The view now, BGR, image_size x image_size.
  cv::Mat image(const Episode& episode, const GuideSession& session) const;
  // "  93.2 s left | hiders 2 | seeker 1 HUMAN | PAUSED"
  std::string status(const Episode& episode, const GuideSession& session) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GuideControls controls_;
};

}  // namespace hns
