#pragma once
// The operator's keys and clicks, and what each does through GuideSession: the one
// input path of the window and of the browser page (hns guide --serve), so the same
// inputs at the same decision steps record the same D_human from either.
//
// Keys: 1-8 select a seeker, Tab or n the next, f toggles the full view, Space
// pauses, Esc or q stops. Left click: the selected seeker goes to that point; right
// click: hand it back and select the next. Clicks are in view pixels (row 0 at the
// top); both views show the whole arena, so a pixel names the same point in either.
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/guide/session.hpp"

namespace hns {

struct GuideInput {
  enum class Kind { Key = 0, LeftClick = 1, RightClick = 2 };
  Kind kind = Kind::Key;
  int key = 0;       // Kind::Key: the key's character (9 Tab, 27 Esc, 32 Space)
  int x = 0, y = 0;  // clicks: the view pixel
  bool operator==(const GuideInput&) const = default;
};

// One input and the decision step of its episode it acted at (the D_human episode's
// `inputs` table: what a replay of the session needs).
struct TimedInput {
  int step = 0;
  GuideInput input;
  bool operator==(const TimedInput&) const = default;
};

// The key and mouse legend both the window's help and the page show.
const std::vector<std::pair<std::string, std::string>>& guide_legend();

class GuideControls {
 public:
  // `image_size`: the view's side in pixels; `extent`: the arena's half side in metres.
  GuideControls(int image_size, double extent) : image_size_(image_size), extent_(extent) {}
  // The operator's view of cfg: guide.view_scale x the maps' size, the arena and its walls.
  static GuideControls of(const Config& cfg) {
    return {cfg.observation.size * cfg.guide.view_scale, cfg.sim.arena.half_size + cfg.sim.arena.wall_thickness};
  }

  // Applies one input at decision step `step` of the episode and logs it; false
  // when it asks to stop the session (Esc, q).
  bool apply(GuideSession& session, const GuideInput& input, int step);
  // The inputs logged since the last call, as EpisodeRecord::operator_inputs rows.
  std::vector<int32_t> take_log();

  bool paused() const { return paused_; }
  bool full_view() const { return full_view_; }
  int image_size() const { return image_size_; }
  // View pixel <-> world metres.
  Vec2 to_world(int x, int y) const;
  std::pair<int, int> to_view(const Vec2& world) const;

 private:
  int image_size_;
  double extent_;
  bool paused_ = false, full_view_ = false;
  std::vector<TimedInput> log_;
};

// EpisodeRecord::operator_inputs rows <-> inputs (throws std::invalid_argument on a
// malformed table).
std::vector<int32_t> input_rows(const std::vector<TimedInput>& inputs);
std::vector<TimedInput> inputs_of_rows(const std::vector<int32_t>& rows);

}  // namespace hns
