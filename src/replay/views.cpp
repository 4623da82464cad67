#include "hns/replay/views.hpp"
#include "hns/util/files.hpp"
#include "hns/util/progress.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <fstream>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "hns/data/dataset.hpp"
#include "hns/policy/episode.hpp"
#include "hns/render/observer.hpp"
#include "hns/render/seeker_maps.hpp"

namespace fs = std::filesystem;

namespace hns {

namespace {

// A frame as PNG bytes, written by the caller with checked writes.
std::string encode_png(const cv::Mat& frame) {
  std::vector<uint8_t> bytes;
  if (!cv::imencode(".png", frame, bytes)) throw RenderError("cannot encode a frame as PNG");
  return std::string(bytes.begin(), bytes.end());
}

// RGBA or RGB buffer -> BGR image.
cv::Mat to_bgr(const std::vector<uint8_t>& pixels, int size, int channels) {
  cv::Mat src(size, size, channels == 4 ? CV_8UC4 : CV_8UC3, const_cast<uint8_t*>(pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(src, bgr, channels == 4 ? cv::COLOR_RGBA2BGR : cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Point to_px(const PixelMap& pm, const Vec2& p) {
  return {int((p.x() + pm.extent) / pm.pixel()), int((pm.extent - p.y()) / pm.pixel())};
}

// Trails, captures, human control and click targets over a god-view frame.
void annotate(cv::Mat& img, const EpisodeRecord& r, int t, const PixelMap& pm) {
  const cv::Scalar seeker_trail(60, 60, 200), hider_trail(60, 160, 60), orange(0, 140, 255), white(255, 255, 255);
  for (int s = 0; s < r.seekers(); ++s)
    for (int k = std::max(1, t - 50); k <= t; ++k)
      cv::line(img, to_px(pm, r.seeker_pose(k - 1, s).position), to_px(pm, r.seeker_pose(k, s).position), seeker_trail, 1);
  for (int h = 0; h < r.hiders(); ++h) {
    for (int k = std::max(1, t - 50); k <= t; ++k)
      if (r.hider_alive(k, h))
        cv::line(img, to_px(pm, r.hider_pose(k - 1, h).position), to_px(pm, r.hider_pose(k, h).position), hider_trail, 1);
    // A caught hider: an X where it was last alive.
    for (int k = 1; k <= t; ++k)
      if (r.hider_alive(k - 1, h) && !r.hider_alive(k, h)) {
        const cv::Point c = to_px(pm, r.hider_pose(k - 1, h).position);
        cv::line(img, c + cv::Point(-6, -6), c + cv::Point(6, 6), white, 2);
        cv::line(img, c + cv::Point(-6, 6), c + cv::Point(6, -6), white, 2);
      }
  }
  if (t >= r.num_steps) return;
  for (int s = 0; s < r.seekers(); ++s) {
    if (r.controller_at(t, s) != 1) continue;
    const cv::Point c = to_px(pm, r.seeker_pose(t, s).position);
    cv::circle(img, c, 10, orange, 2);
    const float* w = &r.waypoint[(static_cast<size_t>(t) * r.seekers() + s) * 2];
    if (std::isnan(w[0])) continue;
    const cv::Point target = to_px(pm, Vec2(w[0], w[1]));
    cv::line(img, c, target, orange, 1);
    cv::drawMarker(img, target, orange, cv::MARKER_CROSS, 14, 2);
  }
}

// "god" -> (god, 0); "seeker:K" / "hider:K" -> that agent, checked against the team size.
struct View {
  enum Kind { God, Seeker, Hider } kind = God;
  int index = 0;
};
View parse_view(const std::string& view, int seekers, int hiders) {
  if (view == "god") return {};
  const auto colon = view.find(':');
  const std::string who = view.substr(0, colon), k = colon == std::string::npos ? "" : view.substr(colon + 1);
  if ((who != "seeker" && who != "hider") || k.empty() || k.find_first_not_of("0123456789") != std::string::npos ||
      k.size() > 3)
    throw RenderError("--view '" + view + "': expected god, seeker:K or hider:K");
  const int team = who == "seeker" ? seekers : hiders;
  if (std::stoi(k) >= team) throw RenderError("--view '" + view + "': index must be 0.." + std::to_string(team - 1));
  return {who == "seeker" ? View::Seeker : View::Hider, std::stoi(k)};
}

// Removes a temporary output (file or folder) unless the command got to the end.
// A replay frame's name: five digits and ".png".
bool is_frame_name(const std::string& name) {
  return name.size() == 9 && name.substr(5) == ".png" &&
         std::all_of(name.begin(), name.begin() + 5, [](char ch) { return ch >= '0' && ch <= '9'; });
}

// Moves finished frames into the folder. Only what a replay wrote there before (its
// numbered PNGs) is replaced; any other file in it is left alone.
void install_frames(const std::string& tmp, const std::string& dir) {
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(dir))
    if (is_frame_name(e.path().filename().string())) fs::remove(e.path());
  for (const auto& e : fs::directory_iterator(tmp)) fs::rename(e.path(), fs::path(dir) / e.path().filename());
  fs::remove(tmp);
  write_file_atomically((fs::path(dir) / kReplayFramesMarker).string(), "frames written by hns replay\n");
}

// The video encoder says nothing of why a write failed: a device with no room left
// is named as the cause.
std::string device_note(const std::string& path, const char* otherwise) {
  const std::string dir = fs::path(path).parent_path().string();
  struct statvfs info {};
  const bool full = ::statvfs(dir.empty() ? "." : dir.c_str(), &info) == 0 && info.f_bavail == 0;
  return io_cause(full ? ENOSPC : 0, otherwise);
}

// The encoder reports no failed write: the finished file is read back, and a video
// with fewer frames than were given (a full disk, above all) is an error.
void check_video(const std::string& tmp, const std::string& video, int frames) {
  sync_file(tmp);
  cv::VideoCapture reader(tmp, cv::CAP_FFMPEG);
  const int got = reader.isOpened() ? static_cast<int>(reader.get(cv::CAP_PROP_FRAME_COUNT)) : 0;
  if (got >= frames) return;
  throw RenderError(video + ": the encoder wrote " + std::to_string(got) + " of " + std::to_string(frames) +
                    " frames" + device_note(tmp, " (a write failed)"));
}

}  // namespace

// H.264 where OpenCV's FFmpeg has an encoder for it, else MPEG-4 part 2: the codec's name.
std::string open_video(cv::VideoWriter& writer, const std::string& tmp, const std::string& video, int fps, cv::Size size) {
  const std::pair<const char*, int> codecs[] = {{"H.264", cv::VideoWriter::fourcc('a', 'v', 'c', '1')},
                                                {"MPEG-4 part 2", cv::VideoWriter::fourcc('m', 'p', '4', 'v')}};
  for (const auto& [name, fourcc] : codecs)
    if (writer.open(tmp, cv::CAP_FFMPEG, fourcc, fps, size)) return name;
  throw RenderError(video + ": cannot open the video writer" + device_note(tmp, " (neither H.264 nor MPEG-4 part 2)"));
}

std::string replay_episode(const EpisodeRecord& r, const Config& cfg, const ReplayOptions& o) {
  const View view = parse_view(o.view, r.seekers(), r.hiders());
  if (o.video.has_value() == o.frames_dir.has_value()) throw RenderError("give one of --video or --frames");
  SceneRenderer god(cfg.sim, o.size);
  god.set_obstacles(r.obstacles);
  TeamObserver observer(cfg.sim, cfg.observation);

  // Write into a temporary name, moved into place when complete; a failure removes it.
  // (A frames folder given as "dir/" gets its partial beside it, not inside.)
  std::string frames_dir = o.frames_dir.value_or("");
  while (frames_dir.size() > 1 && frames_dir.back() == '/') frames_dir.pop_back();
  const std::string tmp = o.video ? *o.video + ".partial.mp4" : frames_dir + ".partial";
  RemoveOnFailure cleanup{tmp};
  cv::VideoWriter writer;
  int frames = 0;
  std::string codec = "PNG";
  if (o.frames_dir) fs::create_directories(tmp);
  replay_observed(r, observer, [&](int t, TeamObserver& seen) {
    const SeekerMaps& m = seen.maps();
    cv::Mat frame;
    if (view.kind == View::God) {
      frame = to_bgr(god.draw_all(state_at(r, t)), o.size, 4);
      annotate(frame, r, t, god.pixels());
    } else if (view.kind == View::Seeker) {
      cv::resize(to_bgr(m.observation(view.index), m.size(), 4), frame, cv::Size(o.size, o.size), 0, 0,
                 cv::INTER_NEAREST);
    } else {
      const int n = cfg.observation.hider_view_size;
      const auto pixels = god.hider_view(state_at(r, t), view.index, cfg.observation.hider_view_radius, n);
      cv::resize(to_bgr(pixels, n, 3), frame, cv::Size(o.size, o.size), 0, 0, cv::INTER_NEAREST);
    }
    if (o.video) {
      if (!writer.isOpened()) codec = open_video(writer, tmp, *o.video, o.fps, frame.size());
      writer.write(frame);
      ++frames;
    } else {
      char name[32];
      std::snprintf(name, sizeof name, "/%05d.png", t);
      write_file_checked(tmp + name, encode_png(frame));
    }
  });
  writer.release();
  if (o.video) {
    check_video(tmp, *o.video, frames);
    rename_file(tmp, *o.video);
  } else
    install_frames(tmp, frames_dir);
  cleanup.done = true;
  return codec;
}

void export_observations(const std::string& in, const std::string& out, const Config& cfg, int size) {
  DatasetReader reader(in);
  ObservationConfig obs = cfg.observation;
  obs.size = size;
  TeamObserver observer(cfg.sim, obs);
  const std::string tmp = out + ".partial";
  RemoveOnFailure cleanup{tmp};
  {
    DatasetWriter writer = DatasetWriter::create(tmp, reader.config_yaml());
    Progress progress("export", static_cast<long>(reader.episodes().size()));
    for (const std::string& name : reader.episodes()) {
      const EpisodeRecord r = reader.read(name);
      const size_t frame = static_cast<size_t>(size) * size * 4;
      std::vector<uint8_t> all(static_cast<size_t>(r.num_steps + 1) * r.seekers() * frame);
      replay_observed(r, observer, [&](int t, TeamObserver& seen) {
        const SeekerMaps& m = seen.maps();
        for (int s = 0; s < r.seekers(); ++s)
          std::copy(m.observation(s).begin(), m.observation(s).end(),
                    all.begin() + (static_cast<size_t>(t) * r.seekers() + s) * frame);
      });
      writer.write(r, &all, size);
      progress.tick();
    }
    progress.finish();
    writer.close();  // a close that fails (a full disk) stops the rename
  }
  rename_file(tmp, out);
  cleanup.done = true;
}

RenderBenchResult bench_render(const Config& cfg, const Setting& setting, int episodes) {
  using Clock = std::chrono::steady_clock;
  // What a learned team's lanes do per decision step: observe, then every stack.
  TeamObserver observer(cfg.sim, cfg.observation);
  std::vector<uint8_t> stack;
  RenderBenchResult result;
  for (int i = 0; i < episodes; ++i) {
    Episode episode(cfg.sim, setting, episode_seed(SeedPurpose::Bench, 0, i), i);
    observer.begin_episode(episode.world().map().obstacles, setting.seekers);
    stack.resize(observer.stack_bytes());
    while (!episode.done()) {
      const auto t0 = Clock::now();
      observer.observe(state_of(episode.world()));
      for (int s = 0; s < setting.seekers; ++s) observer.stack(s, stack.data());
      const auto t1 = Clock::now();
      episode.step();
      const auto t2 = Clock::now();
      result.render_seconds += std::chrono::duration<double>(t1 - t0).count();
      result.sim_seconds += std::chrono::duration<double>(t2 - t1).count();
      result.observations += setting.seekers;
    }
  }
  return result;
}

}  // namespace hns
