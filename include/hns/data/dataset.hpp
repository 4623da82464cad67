#pragma once
// The hns dataset: one HDF5 file of recorded episodes, readable with h5py.
//
// Layout (format "hns-dataset", version 1; see docs in README "Dataset format"):
//   /                       attrs format, format_version, config (resolved YAML)
//   /episodes/<S>v<H>_<idx> attrs seed, setting, index, num_seekers, num_hiders,
//                           success, num_steps, last_capture_s, interventions,
//                           human_seconds, wall_minutes, complete (written last)
//     seekers_pose float32 [T+1,S,3]   hiders_pose float32 [T+1,H,3]
//     hiders_alive uint8 [T+1,H]       controller uint8 [T,S]
//     waypoint float32 [T,S,2] (NaN when none)
//     obstacles float64 [K,4] (type 0 wall, 1 cylinder, 2 L, 3 cross; x, y; yaw rad)
// Each finished episode is flushed to disk; an episode without `complete` is
// from an interrupted run and is redone by --resume.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hns/sim/trajectory.hpp"

namespace hns {

constexpr const char* kDatasetFormat = "hns-dataset";
constexpr int kDatasetVersion = 1;

// A missing, unreadable, foreign or mismatched dataset: one line naming the file.
struct DatasetError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string episode_name(const Setting& setting, int index);

class DatasetWriter {
 public:
  // A new file (replacing any old one); throws DatasetError if it cannot be written.
  static DatasetWriter create(const std::string& path, const std::string& config_yaml);
  // An existing file made with the same config; incomplete episodes are removed.
  static DatasetWriter resume(const std::string& path, const std::string& config_yaml);

  DatasetWriter(DatasetWriter&&) noexcept;
  ~DatasetWriter();

  bool has(const std::string& name) const;
  int complete_count() const;
  // Writes one episode and flushes the file; with `observations`, also
  // obs/seeker_map uint8 [T+1, S, size, size, 4], gzip-compressed.
  void write(const EpisodeRecord& record, const std::vector<uint8_t>* observations = nullptr, int size = 0);
  // Flushes and closes the file.
  void close();

 private:
  struct Impl;
  explicit DatasetWriter(std::unique_ptr<Impl> impl);
  std::string kept_note() const;
  std::unique_ptr<Impl> impl_;
};

class DatasetReader {
 public:
  explicit DatasetReader(const std::string& path);
  ~DatasetReader();
  DatasetReader(DatasetReader&&) noexcept;

  const std::string& config_yaml() const;
  // Names of the complete episodes, in name order.
  const std::vector<std::string>& episodes() const;
  EpisodeRecord read(const std::string& name) const;
  EpisodeRecord read(size_t i) const { return read(episodes().at(i)); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hns
