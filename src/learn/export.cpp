#include "hns/learn/export.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "hns/data/dataset.hpp"
#include "hns/learn/samples.hpp"
#include "hns/util/files.hpp"
#include "hns/util/progress.hpp"

namespace hns {

namespace {

namespace fs = std::filesystem;

// A failed HDF5 call: one line naming the file.
// The cause is the errno HDF5's file driver left (set to 0 before each export).
void check(herr_t status, const std::string& what, const std::string& path) {
  if (status >= 0) return;
  const int err = errno;
  throw DatasetError(path + ": cannot write " + what + io_cause(err));
}

// Creation times off, so the same export is the same bytes.
hid_t untimed(hid_t kind) {
  const hid_t plist = H5Pcreate(kind);
  H5Pset_obj_track_times(plist, false);
  return plist;
}

hid_t make_group(hid_t parent, const std::string& name, const std::string& path) {
  errno = 0;
  const hid_t plist = untimed(H5P_GROUP_CREATE);
  const hid_t id = H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Pclose(plist);
  check(id < 0 ? -1 : 0, "group " + name, path);
  return id;
}

// A dataset of `type` and `dims`; stacks are chunked per sample and gzipped.
void write_array(hid_t group, const std::string& name, hid_t type, const std::vector<hsize_t>& dims, const void* data,
                 const std::string& path, bool compress = false) {
  errno = 0;
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t plist = untimed(H5P_DATASET_CREATE);
  if (compress && dims[0] > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = 1;
    H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(plist, 1);
  }
  const hid_t set = H5Dcreate2(group, name.c_str(), type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Pclose(plist);
  H5Sclose(space);
  check(set < 0 ? -1 : 0, name, path);
  const herr_t status = dims[0] > 0 ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
  H5Dclose(set);
  check(status, name, path);
}

template <class T>
void write_attr(hid_t object, const std::string& name, hid_t type, const T& value, const std::string& path) {
  errno = 0;
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Sclose(space);
  check(attr < 0 ? -1 : 0, "attribute " + name, path);
  const herr_t status = H5Awrite(attr, type, &value);
  H5Aclose(attr);
  check(status, "attribute " + name, path);
}

void write_string_attr(hid_t object, const std::string& name, const std::string& value, const std::string& path) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const char* text = value.c_str();
  write_attr(object, name, type, text, path);
  H5Tclose(type);
}

// Names as fixed-length byte strings, as robomimic's masks store them.
void write_names(hid_t group, const std::string& name, const std::vector<std::string>& names, const std::string& path) {
  size_t width = 1;
  for (const auto& n : names) width = std::max(width, n.size());
  std::vector<char> buffer(names.size() * width, '\0');
  for (size_t i = 0; i < names.size(); ++i) names[i].copy(buffer.data() + i * width, width);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, width);
  write_array(group, name, type, {names.size()}, buffer.data(), path);
  H5Tclose(type);
}

// Whole episodes go to validation exactly as split_by_episode splits samples.
std::vector<uint8_t> validation_episodes(int episodes, const TrainConfig& cfg) {
  std::vector<int> one_each(episodes);
  for (int e = 0; e < episodes; ++e) one_each[e] = e;
  std::vector<uint8_t> is_val(episodes, 0);
  for (size_t i : split_by_episode(one_each, cfg.val_fraction, cfg.seed).val) is_val[i] = 1;
  return is_val;
}

struct DemoArrays {
  std::vector<size_t> samples;  // indices into the sample set: its stacks are read from there
  std::vector<uint8_t> human, done;
  std::vector<float> pose, next_pose, action, reward;
  std::vector<int32_t> step;
};

// Metres per unit of the exported actions: world targets by the arena's half
// size, relative ones by the farthest a seeker goes in the horizon, directions
// are unit vectors already; raw metres: 1.
double action_scale(const Config& cfg, const RobomimicOptions& o) {
  if (o.metres || cfg.train.targets == Targets::Direction) return 1.0;
  if (cfg.train.targets == Targets::World) return cfg.sim.arena.half_size;
  const int horizon = o.target == "il" ? cfg.train.horizon_il : cfg.train.horizon_long;
  const double decision_seconds = double(cfg.sim.time.decision_every) / cfg.sim.time.physics_hz;
  return cfg.sim.agents.seeker_speed * horizon * decision_seconds;
}

// The samples of seeker s of one episode as a demo; actions divided by scale and
// with clip, clipped to [-1, 1] (`clipped` counts the values that were outside).
DemoArrays demo_of(const SampleSet& set, const EpisodeRecord& r, int s, bool il, double scale, bool clip,
                   long& clipped) {
  DemoArrays d;
  const auto pose_at = [&](std::vector<float>& out, int t) {
    const Pose pose = r.seeker_pose(t, s);
    out.insert(out.end(), {float(pose.position.x()), float(pose.position.y()), float(pose.yaw)});
  };
  for (size_t i = 0; i < set.size_n(); ++i) {
    if (set.seeker[i] != s) continue;
    const int t = set.step[i];
    d.samples.push_back(i);
    pose_at(d.pose, t);
    pose_at(d.next_pose, t + 1);
    const float* target = il ? set.targets[i].own_il : set.targets[i].own_long;
    for (int k = 0; k < 2; ++k) {
      const double a = target[k] / scale;
      clipped += clip && std::abs(a) > 1.0 ? 1 : 0;
      d.action.push_back(clip ? float(std::clamp(a, -1.0, 1.0)) : target[k]);
    }
    int caught = 0;
    for (int h = 0; h < r.hiders(); ++h) caught += r.hider_alive(t, h) && !r.hider_alive(t + 1, h) ? 1 : 0;
    d.reward.push_back(float(caught));
    d.human.push_back(set.human[i]);
    d.step.push_back(t);
  }
  d.done.assign(d.step.size(), 0);
  if (!d.done.empty()) d.done.back() = 1;
  return d;
}

// The demo's channels-first stacks [frames*4, n, n] (at t, or at t + 1 for
// next_obs) as robomimic image keys: per frame f (oldest first) frame_<f> uint8
// [T, n, n, 3] (the map's colours) and frame_<f>_self uint8 [T, n, n, 1] (the
// seeker's own disc).
void write_frames(hid_t obs, const SampleSet& set, const std::vector<size_t>& samples, bool next,
                  const std::string& path) {
  const hsize_t T = samples.size(), n = static_cast<hsize_t>(set.size);
  const size_t plane = n * n;
  std::vector<uint8_t> rgb(T * plane * 3), self(T * plane);
  for (int f = 0; f < set.frames; ++f) {
    for (hsize_t t = 0; t < T; ++t) {
      const uint8_t* stack = next ? set.next_stacks.data() + samples[t] * set.stack_bytes : set.stack(samples[t]);
      const uint8_t* channels = stack + static_cast<size_t>(f) * 4 * plane;
      for (size_t p = 0; p < plane; ++p) {
        for (int c = 0; c < 3; ++c) rgb[(t * plane + p) * 3 + c] = channels[c * plane + p];
        self[t * plane + p] = channels[3 * plane + p];
      }
    }
    const std::string key = "frame_" + std::to_string(f);
    write_array(obs, key, H5T_NATIVE_UINT8, {T, n, n, 3}, rgb.data(), path, true);
    write_array(obs, key + "_self", H5T_NATIVE_UINT8, {T, n, n, 1}, self.data(), path, true);
  }
}

// obs or next_obs of a demo: the network's inputs only (frames and pose), so
// robomimic can take every key of the group as an observation.
void write_observations(hid_t demo, bool next, const DemoArrays& d, const SampleSet& set, const std::string& path) {
  const hid_t obs = make_group(demo, next ? "next_obs" : "obs", path);
  write_frames(obs, set, d.samples, next, path);
  write_array(obs, "pose", H5T_NATIVE_FLOAT, {d.samples.size(), 3}, (next ? d.next_pose : d.pose).data(), path);
  H5Gclose(obs);
}

void write_demo(hid_t data, const std::string& name, const DemoArrays& d, const EpisodeRecord& r, int s,
                const std::string& episode, const SampleSet& set, const std::string& path) {
  const hsize_t T = d.step.size();
  const hid_t demo = make_group(data, name, path);
  write_observations(demo, false, d, set, path);
  write_observations(demo, true, d, set, path);
  write_array(demo, "human", H5T_NATIVE_UINT8, {T}, d.human.data(), path);
  write_array(demo, "step", H5T_NATIVE_INT32, {T}, d.step.data(), path);
  write_array(demo, "actions", H5T_NATIVE_FLOAT, {T, 2}, d.action.data(), path);
  write_array(demo, "rewards", H5T_NATIVE_FLOAT, {T}, d.reward.data(), path);
  write_array(demo, "dones", H5T_NATIVE_UINT8, {T}, d.done.data(), path);
  write_attr(demo, "num_samples", H5T_NATIVE_INT64, static_cast<int64_t>(T), path);
  write_attr(demo, "seeker", H5T_NATIVE_INT32, static_cast<int32_t>(s), path);
  write_attr(demo, "episode_seed", H5T_NATIVE_UINT64, static_cast<uint64_t>(r.seed), path);
  write_string_attr(demo, "episode", episode, path);
  H5Gclose(demo);
}

// robomimic's env metadata. type 4 is none of robomimic's EnvType values (1
// robosuite, 2 gym, 3 iGibson): robomimic trains on the file, but its own
// rollouts cannot build the env; roll out through hns.ParallelEnv instead.
std::string env_args(const Config& cfg, const RobomimicOptions& o, double scale) {
  nlohmann::json j;
  j["env_name"] = "hns_hide_and_seek";
  j["type"] = 4;
  j["env_kwargs"] = {{"observation_size", cfg.observation.size},
                     {"frames", cfg.observation.frames},
                     {"frame_spacing", cfg.observation.frame_spacing},
                     {"arena_half_size", cfg.sim.arena.half_size},
                     {"target", o.target},
                     {"targets", choice_name(cfg.train.targets)},
                     {"relative_targets", cfg.train.targets == Targets::Relative},
                     {"action_scale", scale}};
  j["note"] = "type 4 is no robomimic EnvType: train with experiment.rollout.enabled=false and roll out "
              "with hns.ParallelEnv; waypoint = action * action_scale (+ the seeker's position for relative "
              "targets)";
  return j.dump();
}

struct FileCloser {
  hid_t id;
  ~FileCloser() {
    if (id >= 0) H5Fclose(id);
  }
};

}  // namespace

RobomimicSummary export_robomimic(const std::vector<std::string>& datasets, const std::string& out, const Config& cfg,
                                  const RobomimicOptions& o) {
  if (o.target != "il" && o.target != "long") throw std::invalid_argument("--target must be il or long, not " + o.target);
  const bool il = o.target == "il";
  const double scale = action_scale(cfg, o);
  std::vector<std::pair<size_t, std::string>> episodes;
  std::vector<DatasetReader> readers;
  for (const auto& path : datasets) {
    readers.emplace_back(path);
    for (const auto& name : readers.back().episodes()) episodes.emplace_back(readers.size() - 1, name);
  }
  const std::vector<uint8_t> is_val = validation_episodes(static_cast<int>(episodes.size()), cfg.train);
  const std::string tmp = out + ".partial";
  RemoveOnFailure cleanup{tmp};
  RobomimicSummary summary;
  summary.action_scale = scale;
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    errno = 0;
    FileCloser file{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)};
    check(file.id < 0 ? -1 : 0, "the file", out);
    const hid_t data = make_group(file.id, "data", out);
    std::vector<std::string> train, valid;
    Progress progress("export robomimic", static_cast<long>(episodes.size()));
    for (size_t e = 0; e < episodes.size(); ++e) {
      const EpisodeRecord r = readers[episodes[e].first].read(episodes[e].second);
      const SampleSet set = samples_from_records({r}, cfg, cfg.train.subset, true);
      for (int s = 0; s < r.seekers(); ++s) {
        const DemoArrays d = demo_of(set, r, s, il, scale, !o.metres, summary.clipped);
        const std::string name = "demo_" + std::to_string(summary.demos++);
        write_demo(data, name, d, r, s, episodes[e].second, set, out);
        (is_val[e] ? valid : train).push_back(name);
        summary.samples += static_cast<long>(d.step.size());
      }
      progress.tick();
    }
    progress.finish();
    write_attr(data, "total", H5T_NATIVE_INT64, static_cast<int64_t>(summary.samples), out);
    write_string_attr(data, "env_args", env_args(cfg, o, scale), out);
    write_string_attr(data, "hns_config", to_yaml(cfg), out);
    write_string_attr(data, "target", o.target, out);
    write_string_attr(data, "targets", choice_name(cfg.train.targets), out);
    write_attr(data, "action_scale", H5T_NATIVE_DOUBLE, scale, out);
    write_attr(data, "actions_clipped", H5T_NATIVE_INT64, static_cast<int64_t>(summary.clipped), out);
    write_attr(data, "horizon", H5T_NATIVE_INT32, static_cast<int32_t>(il ? cfg.train.horizon_il : cfg.train.horizon_long), out);
    write_attr(data, "relative_targets", H5T_NATIVE_INT32, static_cast<int32_t>(cfg.train.targets == Targets::Relative), out);
    write_attr(data, "frames", H5T_NATIVE_INT32, static_cast<int32_t>(cfg.observation.frames), out);
    write_attr(data, "size", H5T_NATIVE_INT32, static_cast<int32_t>(cfg.observation.size), out);
    H5Gclose(data);
    const hid_t mask = make_group(file.id, "mask", out);
    write_names(mask, "train", train, out);
    write_names(mask, "valid", valid, out);
    H5Gclose(mask);
    summary.train = static_cast<int>(train.size());
    summary.valid = static_cast<int>(valid.size());
    errno = 0;
    check(H5Fflush(file.id, H5F_SCOPE_GLOBAL), "the file", out);
    const hid_t id = file.id;
    file.id = -1;
    check(H5Fclose(id), "the file", out);
  }
  rename_file(tmp, out);
  cleanup.done = true;
  return summary;
}

}  // namespace hns
