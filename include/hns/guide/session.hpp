#pragma once
// The intervention recorder's input path: one operator selects one seeker at a
// time and clicks destinations. A person (the window) and the scripted operator
// both act only through this class.
//
// Left click: the selected seeker is under human control until it arrives, then
// its own policy resumes. Right click: hand it back and select the next seeker.
// At most one seeker is under human control at any time.
#include "hns/policy/episode.hpp"

namespace hns {

class GuideSession {
 public:
  explicit GuideSession(Episode& episode) : episode_(episode) {}

  int selected() const { return selected_; }
  void select(int seeker);
  void select_next();
  // Left click at a world position: the selected seeker goes there.
  void click(const Vec2& target);
  // Right click: hand the selected seeker back and select the next one.
  void hand_back();

  // Whether the seeker is under human control now.
  bool human_controlled(int seeker) const;
  int interventions() const { return interventions_; }
  double last_click_time() const { return last_click_; }

 private:
  Episode& episode_;
  int selected_ = 0;
  int interventions_ = 0;
  double last_click_ = -1e9;
};

}  // namespace hns
