#pragma once
// Looking at episodes: god views and seeker views as videos or PNG frames,
// exported observation datasets, and the renderer benchmark.
#include <optional>
#include <string>

#include "hns/config/config.hpp"
#include "hns/sim/trajectory.hpp"

namespace hns {

// Marks a folder of replay frames: a later replay replaces only its numbered PNGs.
inline constexpr const char* kReplayFramesMarker = ".hns-replay";

struct ReplayOptions {
  std::string view = "god";  // "god" or "seeker:K"
  int size = 512;            // pixels of the god view
  int fps = 10;
  std::optional<std::string> video;       // .mp4 path
  std::optional<std::string> frames_dir;  // PNG folder instead
};

// Renders every decision step of a recorded episode. Throws RenderError on bad
// options or an output that cannot be written (nothing half-written is left).
// Returns the codec used: "H.264" where OpenCV's FFmpeg can encode it, else
// "MPEG-4 part 2"; "PNG" for frames.
std::string replay_episode(const EpisodeRecord& record, const Config& cfg, const ReplayOptions& options);

// Copies a dataset and adds obs/seeker_map uint8 [T+1, S, H, W, 4] (gzip) to every episode.
void export_observations(const std::string& in, const std::string& out, const Config& cfg, int size);

struct RenderBenchResult {
  long observations = 0;
  double sim_seconds = 0.0;
  double render_seconds = 0.0;
  double obs_per_second() const { return observations / (sim_seconds + render_seconds); }
  double render_only_per_second() const { return observations / render_seconds; }
};

// Live heuristic episodes of `setting` with every seeker's map drawn at each decision step.
RenderBenchResult bench_render(const Config& cfg, const Setting& setting, int episodes);

}  // namespace hns
