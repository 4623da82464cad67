#include "hns/guide/controls.hpp"

#include <stdexcept>

namespace hns {

const std::vector<std::pair<std::string, std::string>>& guide_legend() {
  static const std::vector<std::pair<std::string, std::string>> legend = {
      {"1-8", "select that seeker"},
      {"Tab / n", "select the next seeker"},
      {"left click", "send the selected seeker there (it is under your control until it arrives)"},
      {"right click", "hand the selected seeker back to its own policy and select the next"},
      {"f", "toggle the full view (the seeker's own map otherwise)"},
      {"Space", "pause / resume"},
      {"Esc / q", "stop (the episode in progress is kept, truncated)"},
  };
  return legend;
}

bool GuideControls::apply(GuideSession& session, const GuideInput& in, int step) {
  log_.push_back({step, in});
  switch (in.kind) {
    case GuideInput::Kind::Key:
      if (in.key == 27 || in.key == 'q') return false;
      if (in.key >= '1' && in.key <= '8') session.select(in.key - '1');
      if (in.key == 9 || in.key == 'n') session.select_next();
      if (in.key == 'f') full_view_ = !full_view_;
      if (in.key == ' ') paused_ = !paused_;
      return true;
    case GuideInput::Kind::LeftClick:
    case GuideInput::Kind::RightClick:
      // Outside the view (the window's status band): nothing.
      if (in.x < 0 || in.y < 0 || in.x >= image_size_ || in.y >= image_size_) return true;
      if (in.kind == GuideInput::Kind::LeftClick)
        session.click(to_world(in.x, in.y));
      else
        session.hand_back();
      return true;
  }
  return true;
}

std::vector<int32_t> GuideControls::take_log() {
  std::vector<int32_t> rows = input_rows(log_);
  log_.clear();
  return rows;
}

std::vector<int32_t> input_rows(const std::vector<TimedInput>& inputs) {
  std::vector<int32_t> rows;
  for (const TimedInput& t : inputs)
    rows.insert(rows.end(), {t.step, static_cast<int32_t>(t.input.kind), t.input.key, t.input.x, t.input.y});
  return rows;
}

std::vector<TimedInput> inputs_of_rows(const std::vector<int32_t>& rows) {
  if (rows.size() % 5 != 0) throw std::invalid_argument("operator inputs: not rows of 5 values");
  std::vector<TimedInput> inputs;
  for (size_t i = 0; i < rows.size(); i += 5) {
    if (rows[i + 1] < 0 || rows[i + 1] > 2)
      throw std::invalid_argument("operator inputs: kind " + std::to_string(rows[i + 1]) + " is not 0, 1 or 2");
    inputs.push_back({rows[i], {static_cast<GuideInput::Kind>(rows[i + 1]), rows[i + 2], rows[i + 3], rows[i + 4]}});
  }
  return inputs;
}

Vec2 GuideControls::to_world(int x, int y) const {
  return {-extent_ + (x + 0.5) / image_size_ * 2 * extent_, extent_ - (y + 0.5) / image_size_ * 2 * extent_};
}

std::pair<int, int> GuideControls::to_view(const Vec2& w) const {
  return {int((w.x() + extent_) / (2 * extent_) * image_size_), int((extent_ - w.y()) / (2 * extent_) * image_size_)};
}

}  // namespace hns
