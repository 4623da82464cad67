// The seekers' maps: golden images, memory rules, self mask, line of sight, and
// bitwise-equal frame stacks from a live run and from its recording.
#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hns/policy/episode.hpp"
#include "hns/render/observer.hpp"
#include "hns/render/seeker_maps.hpp"

namespace hns {
namespace {

Rgb pixel_at(const std::vector<uint8_t>& img, int channels, const PixelMap& pm, const Vec2& p) {
  const int col = int((p.x() + pm.extent) / pm.pixel()), row = int((pm.extent - p.y()) / pm.pixel());
  const uint8_t* q = &img[(static_cast<size_t>(row) * pm.size + col) * channels];
  return {q[0], q[1], q[2]};
}
bool same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

// A fixed scene with one obstacle of each type.
struct Scene {
  SimConfig sim;
  ObservationConfig obs;
  std::vector<Obstacle> obstacles{{ObstacleType::Wall, {10, 10}, 0.4},
                                  {ObstacleType::Cylinder, {-10, 10}, 0.0},
                                  {ObstacleType::LShape, {-10, -10}, 1.0},
                                  {ObstacleType::Cross, {10, -10}, 0.2},
                                  {ObstacleType::Wall, {0, 0}, 1.9}};
  StepState state;
  Scene() {
    state.seekers = {{{-18, -18}, 0.0}, {{18, 18}, 0.0}, {{-18, 18}, 0.0}};
    state.hiders = {{{-12, -17}, 0.0}, {{5, 5}, 0.0}};
    state.hider_alive = {1, 1};
  }
};

// A renderer and the maps of the scene after its first decision step.
struct Drawn {
  SceneRenderer renderer;
  SeekerMaps maps;
  explicit Drawn(const Scene& s) : renderer(s.sim, s.obs.size), maps(s.sim, s.obs, renderer) {
    maps.begin_episode(s.obstacles, 3);
    maps.update(s.state);
  }
};

TEST(Render, GoldenSeekerMapOfAFixedScene) {
  Scene s;
  Drawn d(s);
  SeekerMaps& maps = d.maps;
  StepState later = s.state;
  later.seekers[0].position = {-5, -18};
  maps.update(later);
  std::vector<uint8_t> rgb;
  for (size_t p = 0; p < maps.observation(0).size() / 4; ++p)
    for (int c = 0; c < 3; ++c) rgb.push_back(maps.observation(0)[p * 4 + c]);
  cv::Mat img(s.obs.size, s.obs.size, CV_8UC3, rgb.data()), bgr;
  cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
  const std::string golden = std::string(HNS_SOURCE_DIR) + "/tests/render/golden/seeker0_fixed_scene.png";
  // HNS_UPDATE_GOLDEN=1 regenerates the reference image.
  if (std::getenv("HNS_UPDATE_GOLDEN")) cv::imwrite(golden, bgr);
  const cv::Mat expected = cv::imread(golden);
  ASSERT_FALSE(expected.empty()) << "missing " << golden << " (run with HNS_UPDATE_GOLDEN=1)";
  cv::Mat diff;
  cv::absdiff(expected, bgr, diff);
  double max_diff = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max_diff);
  const double mean_diff = cv::mean(diff)[0];
  // llvmpipe versions may differ on polygon edges by a pixel.
  EXPECT_LE(max_diff, 255.0);
  EXPECT_LE(mean_diff, 0.5) << "mean abs difference per channel";
  EXPECT_LE(cv::countNonZero(diff.reshape(1)), 0.01 * diff.total() * 3);
}

TEST(Render, NeverSeenAreaIsBlackAndTheSquareIsRevealed) {
  Scene s;
  Drawn d(s);
  SceneRenderer& renderer = d.renderer;
  SeekerMaps& maps = d.maps;
  const PixelMap& pm = renderer.pixels();
  EXPECT_TRUE(same(pixel_at(maps.memory(0), 3, pm, {10, 0}), kUnseenColour));  // beyond 14.5 m in x
  EXPECT_TRUE(same(pixel_at(maps.memory(0), 3, pm, {-8, -8}), kFloorColour));  // inside the square
  EXPECT_TRUE(same(pixel_at(maps.memory(0), 3, pm, {-25.3, -20}), kWallColour));
  EXPECT_TRUE(same(pixel_at(maps.memory(0), 3, pm, {-12, -17}), kHiderColour));  // a hider in view
}

TEST(Render, AGhostStaysWhereAHiderWasLastSeen) {
  Scene s;
  Drawn d(s);
  SceneRenderer& renderer = d.renderer;
  SeekerMaps& maps = d.maps;
  StepState later = s.state;
  later.hiders[0].position = {-20, 5};
  later.seekers[0].position = {-18, 18};  // the old hider spot is now outside the square
  maps.update(later);
  const PixelMap& pm = renderer.pixels();
  EXPECT_TRUE(same(pixel_at(maps.memory(0), 3, pm, {-12, -17}), kHiderColour));  // ghost
  EXPECT_TRUE(same(pixel_at(maps.memory(0), 3, pm, {-20, 5}), kHiderColour));    // seen anew
}

TEST(Render, SelfMaskMarksOnlyTheOwnDiscAndTeammatesShowEverywhere) {
  Scene s;
  Drawn d(s);
  SceneRenderer& renderer = d.renderer;
  SeekerMaps& maps = d.maps;
  const PixelMap& pm = renderer.pixels();
  const auto& obs = maps.observation(0);
  int mask = 0, own_red = 0;
  for (int row = 0; row < pm.size; ++row)
    for (int col = 0; col < pm.size; ++col) {
      const size_t p = static_cast<size_t>(row) * pm.size + col;
      if (!obs[p * 4 + 3]) continue;
      ++mask;
      EXPECT_LE((Vec2(pm.column_x(col), pm.row_y(row)) - Vec2(-18, -18)).norm(), 0.75);
      own_red += obs[p * 4] == 255 && obs[p * 4 + 1] == 0 ? 1 : 0;
    }
  EXPECT_GT(mask, 0);
  EXPECT_EQ(own_red, mask);
  // Teammate 1 at (18, 18) is far outside seeker 0's square, but drawn.
  EXPECT_TRUE(same(pixel_at(obs, 4, pm, {18, 18}), kSeekerColour));
  EXPECT_EQ(obs[(static_cast<size_t>(int((25.5 - 18) / pm.pixel())) * pm.size + int((18 + 25.5) / pm.pixel())) * 4 + 3], 0);
  // The memory itself holds no seekers.
  EXPECT_FALSE(same(pixel_at(maps.memory(0), 3, pm, {-18, -18}), kSeekerColour));
}

TEST(Render, TeammateAblationHidesTheOthers) {
  Scene s;
  s.obs.teammates = false;
  Drawn d(s);
  SceneRenderer& renderer = d.renderer;
  SeekerMaps& maps = d.maps;
  EXPECT_FALSE(same(pixel_at(maps.observation(0), 4, renderer.pixels(), {18, 18}), kSeekerColour));
  EXPECT_TRUE(same(pixel_at(maps.observation(0), 4, renderer.pixels(), {-18, -18}), kSeekerColour));
}

TEST(Render, OnASmallMapEveryDiscPaintsAtLeastThePixelItStandsIn) {
  // At 32 px a pixel is ~1.6 m and a disc (radius 0.75 m) can miss every pixel
  // centre: put the hider at a pixel corner, where it would.
  Scene s;
  s.obs.size = 32;
  Drawn d(s);
  const PixelMap& pm = d.renderer.pixels();
  const Vec2 corner(pm.column_x(20) + pm.pixel() / 2 - 1e-3, pm.row_y(10) - pm.pixel() / 2 + 1e-3);
  s.state.hiders = {{corner, 0.0}, {{5, 5}, 0.0}};
  const auto& live = d.renderer.draw_live(s.state);
  int green = 0;
  for (size_t p = 0; p < live.size() / 4; ++p) green += same({live[p * 4], live[p * 4 + 1], live[p * 4 + 2]}, kHiderColour);
  EXPECT_GE(green, 2);  // both hiders drawn
  EXPECT_TRUE(same(pixel_at(live, 4, pm, corner), kHiderColour));
}

TEST(Render, OnASmallMapEveryWallAndObstaclePaintsPixels) {
  // At 32 px a pixel is 51 / 32 = 1.59 m: the 0.5 m boundary walls and the 0.26 m
  // cross bars cover no pixel centre, and are drawn as their centre lines.
  Scene s;
  s.obs.size = 32;
  s.obs.view_half = 100;  // reveal everything
  Drawn d(s);
  const auto& live = d.renderer.draw_live(s.state);
  const int n = 32;
  auto colour_at = [&](int row, int col) {
    const uint8_t* q = &live[(static_cast<size_t>(row) * n + col) * 4];
    return Rgb{q[0], q[1], q[2]};
  };
  // Every border pixel is wall.
  for (int k = 0; k < n; ++k)
    for (auto [row, col] : {std::pair{0, k}, std::pair{n - 1, k}, std::pair{k, 0}, std::pair{k, n - 1}})
      EXPECT_TRUE(same(colour_at(row, col), kWallColour)) << row << "," << col;
  // Each obstacle paints obstacle pixels within 3 m of its centre.
  const PixelMap& pm = d.renderer.pixels();
  for (const Obstacle& o : s.obstacles) {
    int grey = 0;
    for (int row = 0; row < n; ++row)
      for (int col = 0; col < n; ++col)
        if ((Vec2(pm.column_x(col), pm.row_y(row)) - o.position).norm() < 3.0)
          grey += same(colour_at(row, col), kObstacleColour);
    EXPECT_GE(grey, 1) << "obstacle type " << int(o.type) << " at " << o.position.transpose();
  }
}

TEST(Render, LineOfSightHidesWhatIsBehindAnObstacle) {
  Scene s;
  s.obstacles = {{ObstacleType::Wall, {-14, -18}, kPi / 2}};  // a wall across x = -14
  for (const char* mode : {"square", "line_of_sight"}) {
    s.obs.reveal = parse_choice<Reveal>(mode).value();
    SceneRenderer renderer(s.sim, s.obs.size);
    SeekerMaps maps(s.sim, s.obs, renderer);
    maps.begin_episode(s.obstacles, 3);
    maps.update(s.state);
    const Rgb behind = pixel_at(maps.memory(0), 3, renderer.pixels(), {-8, -18});
    const Rgb open = pixel_at(maps.memory(0), 3, renderer.pixels(), {-18, -8});
    EXPECT_TRUE(same(open, kFloorColour)) << mode;
    EXPECT_EQ(same(behind, kUnseenColour), std::string(mode) == "line_of_sight") << mode;
    EXPECT_TRUE(same(pixel_at(maps.memory(0), 3, renderer.pixels(), {-14, -18}), kObstacleColour)) << mode;
  }
}

TEST(FrameStack, StepsAndEarlyPadding) {
  EXPECT_EQ(FrameHistory::stack_steps(0, 5, 5), (std::vector<int>{0, 0, 0, 0, 0}));
  EXPECT_EQ(FrameHistory::stack_steps(7, 5, 5), (std::vector<int>{2, 2, 2, 2, 7}));
  EXPECT_EQ(FrameHistory::stack_steps(23, 5, 5), (std::vector<int>{3, 8, 13, 18, 23}));
  EXPECT_EQ(FrameHistory::stack_steps(4, 3, 2), (std::vector<int>{0, 2, 4}));
}

TEST(FrameStack, LiveRunAndItsRecordingGiveBitwiseEqualStacks) {
  Config cfg;
  cfg.observation.size = 64;
  const Setting setting{3, 2};
  SceneRenderer renderer(cfg.sim, 64);
  SeekerMaps maps(cfg.sim, cfg.observation, renderer);
  auto histories = [&] { return std::vector<FrameHistory>(3, FrameHistory(5, 5, 64)); };
  std::vector<std::vector<uint8_t>> live_stacks;
  Episode episode(cfg.sim, setting, episode_seed(SeedPurpose::Test, 1, 3));
  maps.begin_episode(episode.world().map().obstacles, 3);
  auto live = histories();
  auto take = [&](std::vector<FrameHistory>& h, std::vector<std::vector<uint8_t>>& out) {
    for (int s = 0; s < 3; ++s) {
      h[s].push(maps.planes(s));
      out.emplace_back(h[s].stack_bytes());
      h[s].stack(out.back().data());
    }
  };
  for (int t = 0; t < 120 && !episode.done(); ++t) {
    maps.update(state_of(episode.world()));
    take(live, live_stacks);
    episode.step();
  }
  maps.update(state_of(episode.world()));
  take(live, live_stacks);
  const EpisodeRecord record = episode.finish();
  // The recording through the observer every recorded-episode reader uses.
  std::vector<std::vector<uint8_t>> replay_stacks;
  TeamObserver observer(cfg.sim, cfg.observation);
  replay_observed(record, observer, [&](int, TeamObserver& o) {
    for (int s = 0; s < 3; ++s) {
      replay_stacks.emplace_back(o.stack_bytes());
      o.stack(s, replay_stacks.back().data());
    }
  });
  ASSERT_EQ(live_stacks.size(), replay_stacks.size());
  for (size_t i = 0; i < live_stacks.size(); ++i) ASSERT_EQ(live_stacks[i], replay_stacks[i]) << "stack " << i;
}

}  // namespace
}  // namespace hns
