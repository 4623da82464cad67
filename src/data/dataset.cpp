#include "hns/data/dataset.hpp"

#include <H5Cpp.h>
#include <hdf5.h>
#include <sys/prctl.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>
#include <filesystem>
#include <iostream>

#include "hns/config/compare.hpp"
#include "hns/util/files.hpp"

namespace hns {

namespace {

// HDF5 stores creation times in object headers by default; turning that off makes
// equal datasets byte-identical files.
H5::Group create_group(const H5::CommonFG& parent, hid_t parent_id, const std::string& name) {
  (void)parent;
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(gcpl, false);
  const hid_t id = H5Gcreate2(parent_id, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (id < 0) throw H5::GroupIException("create_group", "cannot create group " + name);
  H5::Group group(id);
  H5Gclose(id);  // H5::Group(id) took its own reference
  return group;
}

H5::DSetCreatPropList dataset_plist() {
  H5::DSetCreatPropList plist;
  H5Pset_obj_track_times(plist.getId(), false);
  return plist;
}

H5::StrType string_type() { return H5::StrType(H5::PredType::C_S1, H5T_VARIABLE); }

template <class T>
H5::PredType pred_type();
template <>
H5::PredType pred_type<float>() { return H5::PredType::NATIVE_FLOAT; }
template <>
H5::PredType pred_type<uint8_t>() { return H5::PredType::NATIVE_UINT8; }
template <>
H5::PredType pred_type<int32_t>() { return H5::PredType::NATIVE_INT32; }
template <>
H5::PredType pred_type<int64_t>() { return H5::PredType::NATIVE_INT64; }
template <>
H5::PredType pred_type<uint64_t>() { return H5::PredType::NATIVE_UINT64; }
template <>
H5::PredType pred_type<double>() { return H5::PredType::NATIVE_DOUBLE; }

void write_string_attr(H5::H5Object& obj, const char* name, const std::string& value) {
  H5::Attribute attr = obj.createAttribute(name, string_type(), H5::DataSpace(H5S_SCALAR));
  const char* c = value.c_str();
  attr.write(string_type(), &c);
}

std::string read_string_attr(const H5::H5Object& obj, const char* name) {
  H5::Attribute attr = obj.openAttribute(name);
  std::string value;
  attr.read(attr.getStrType(), value);
  return value;
}

template <class T>
void write_attr(H5::H5Object& obj, const char* name, T value) {
  H5::Attribute attr = obj.createAttribute(name, pred_type<T>(), H5::DataSpace(H5S_SCALAR));
  attr.write(pred_type<T>(), &value);
}

template <class T>
T read_attr(const H5::H5Object& obj, const char* name) {
  T value{};
  obj.openAttribute(name).read(pred_type<T>(), &value);
  return value;
}

template <class T>
void write_array(H5::Group& group, const char* name, const std::vector<T>& data, std::vector<hsize_t> dims) {
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DataSet ds = group.createDataSet(name, pred_type<T>(), space, dataset_plist());
  if (!data.empty()) ds.write(data.data(), pred_type<T>());
}

template <class T>
std::vector<T> read_array(const H5::Group& group, const char* name, size_t expected) {
  H5::DataSet ds = group.openDataSet(name);
  const hssize_t n = ds.getSpace().getSimpleExtentNpoints();
  if (static_cast<size_t>(n) != expected)
    throw DatasetError(std::string("dataset '") + name + "' has " + std::to_string(n) + " values, expected " +
                       std::to_string(expected));
  std::vector<T> data(expected);
  if (expected) ds.read(data.data(), pred_type<T>());
  return data;
}

// HDF5 1.10 can loop forever on some corrupt files (a damaged global heap, found by
// scripts/fuzz): every open and episode read runs under a deadline, past which the
// process stops with one line instead of hanging. HNS_READ_TIMEOUT_S sets it (120 s).
// Seconds a single read may take (HNS_READ_TIMEOUT_S, default 120).
double read_timeout_s() {
  const char* v = std::getenv("HNS_READ_TIMEOUT_S");
  return v ? std::max(1.0, std::atof(v)) : 120.0;
}

class ReadWatchdog {
 public:
  static ReadWatchdog& instance() {
    static ReadWatchdog* dog = new ReadWatchdog();  // never destroyed: its thread outlives main
    return *dog;
  }
  void arm(const std::string& path) {
    std::lock_guard lock(mutex_);
    path_ = path;
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(timeout_s_));
    armed_ = true;
  }
  void disarm() {
    std::lock_guard lock(mutex_);
    armed_ = false;
  }

 private:
  ReadWatchdog() {
    timeout_s_ = read_timeout_s();
    std::thread([this] { watch(); }).detach();
  }
  void watch() {
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      std::lock_guard lock(mutex_);
      if (armed_ && std::chrono::steady_clock::now() > deadline_) {
        std::fprintf(stderr, "hns: error: %s: the HDF5 library stopped responding reading it (corrupt file?)\n",
                     path_.c_str());
        std::fflush(stderr);
        std::_Exit(2);
      }
    }
  }
  std::mutex mutex_;
  std::string path_;
  std::chrono::steady_clock::time_point deadline_;
  bool armed_ = false;
  double timeout_s_ = 120;
};

// HDF5 1.10 also crashes (or loops) reading variable-length strings from a damaged
// global heap, and hns stores its strings that way. Before a file is read in this
// process, a forked child reads every string it holds; if the child dies or hangs,
// the file is reported corrupt instead of taking the command down.
void preflight_strings(const std::string& path) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan's allocator does not survive fork() in a process with threads (the child
  // deadlocks): a sanitizer build reads in this process, and its test run leaves out
  // the files made to crash HDF5 (scripts/test --sanitize).
  (void)path;
  return;
#endif
  std::fflush(nullptr);
  const pid_t child = ::fork();
  if (child < 0) return;  // no fork: read it directly
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlives the command
    ::alarm(static_cast<unsigned>(std::ceil(read_timeout_s())));  // a hang ends it (SIGALRM)
    try {
      H5::Exception::dontPrint();
      H5::H5File file(path, H5F_ACC_RDONLY);
      for (const char* attr : {"format", "config"})
        if (file.attrExists(attr)) read_string_attr(file, attr);
      if (file.nameExists("episodes")) {
        H5::Group episodes = file.openGroup("episodes");
        for (hsize_t i = 0; i < episodes.getNumObjs(); ++i) {
          H5::Group g = episodes.openGroup(episodes.getObjnameByIdx(i));
          if (g.attrExists("setting")) read_string_attr(g, "setting");
        }
      }
    } catch (...) {
    }
    std::_Exit(0);  // other damage is for the reader itself to report
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM)
    throw DatasetError(path + ": corrupt (the HDF5 library stops responding reading its metadata)");
  if (WIFSIGNALED(status)) throw DatasetError(path + ": corrupt (the HDF5 library crashes reading its metadata)");
}

// Arms the watchdog for one read.
struct WatchedRead {
  explicit WatchedRead(const std::string& path) { ReadWatchdog::instance().arm(path); }
  ~WatchedRead() { ReadWatchdog::instance().disarm(); }
};

// HDF5's C++ wrapper prints close failures from its destructors to std::cerr while
// an error unwinds; the one line hns reports says it all.
struct QuietCerr {
  std::streambuf* saved = std::cerr.rdbuf(nullptr);
  ~QuietCerr() { std::cerr.rdbuf(saved); }
};

bool is_complete(const H5::Group& group) { return group.attrExists("complete"); }

std::vector<std::string> group_names(const H5::Group& group) {
  std::vector<std::string> names;
  for (hsize_t i = 0; i < group.getNumObjs(); ++i) names.push_back(group.getObjnameByIdx(i));
  std::sort(names.begin(), names.end());
  return names;
}

// Opens a file as an hns dataset or throws a one-line DatasetError.
H5::H5File open_dataset(const std::string& path, unsigned flags) {
  if (!std::filesystem::exists(path)) throw DatasetError(path + ": no such file");
  H5::H5File file;
  try {
    if (!H5::H5File::isHdf5(path)) throw DatasetError(path + ": not an HDF5 file");
    preflight_strings(path);
    file.openFile(path, flags);
  } catch (const H5::Exception&) {
    throw DatasetError(path + ": cannot open as HDF5 (corrupt or locked)");
  }
  try {
    if (!file.attrExists("format") || read_string_attr(file, "format") != kDatasetFormat)
      throw DatasetError(path + ": not an hns dataset (no format = \"hns-dataset\" attribute)");
    const auto version = read_attr<int64_t>(file, "format_version");
    if (version != kDatasetVersion)
      throw DatasetError(path + ": dataset format version " + std::to_string(version) + ", this build reads " +
                         std::to_string(kDatasetVersion));
  } catch (const H5::Exception&) {
    throw DatasetError(path + ": unreadable hns dataset header");
  }
  return file;
}

}  // namespace

std::string episode_name(const Setting& setting, int index) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%06d", setting.name().c_str(), index);
  return buf;
}

// ---- writer ----------------------------------------------------------------

struct DatasetWriter::Impl {
  std::string path;
  H5::H5File file;
  H5::Group episodes;
  int complete = 0;
  bool created = false;  // made by this writer, not resumed
  bool failed = false;   // a write failed (a full disk)
};

DatasetWriter::DatasetWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DatasetWriter::DatasetWriter(DatasetWriter&&) noexcept = default;
DatasetWriter::~DatasetWriter() {
  // Never throws: a destructor runs while an error is already on its way out. A file
  // this writer made that holds no finished episode is not left behind on failure.
  const bool remove = impl_ && impl_->failed && impl_->created && impl_->complete == 0;
  const std::string path = impl_ ? impl_->path : "";
  try {
    if (impl_) close();
  } catch (const DatasetError&) {
  }
  if (remove) std::remove(path.c_str());
}

DatasetWriter DatasetWriter::create(const std::string& path, const std::string& config_yaml) {
  H5::Exception::dontPrint();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->created = true;
  errno = 0;
  try {
    impl->file = H5::H5File(path, H5F_ACC_TRUNC);
    write_string_attr(impl->file, "format", kDatasetFormat);
    write_attr<int64_t>(impl->file, "format_version", kDatasetVersion);
    write_string_attr(impl->file, "config", config_yaml);
    impl->episodes = create_group(impl->file, impl->file.getId(), "episodes");
    impl->file.flush(H5F_SCOPE_GLOBAL);
  } catch (const H5::Exception&) {
    const int err = errno;
    {
      const QuietCerr quiet;
      try {
        impl->file.close();
      } catch (const H5::Exception&) {
      }
    }
    std::remove(path.c_str());  // no empty dataset under the output's name
    throw DatasetError(path + ": cannot create the output file" + io_cause(err, " (check the folder exists and is writable)"));
  }
  return DatasetWriter(std::move(impl));
}

DatasetWriter DatasetWriter::resume(const std::string& path, const std::string& config_yaml) {
  H5::Exception::dontPrint();
  const WatchedRead watched(path);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->file = open_dataset(path, H5F_ACC_RDWR);
  // Keys that do not shape the episodes (threads, the episode count, other commands'
  // sections) may change.
  const std::string stored = read_string_attr(impl->file, "config");
  if (const auto diff = first_config_difference(stored, config_yaml, dataset_resume_free_keys(stored)))
    throw DatasetError(path + ": made with another config (" + *diff + "); --resume needs the same config and flags");
  if (stored != config_yaml) {  // the file says how it was completed
    impl->file.removeAttr("config");
    write_string_attr(impl->file, "config", config_yaml);
  }
  // Drop the episode an interrupted run was writing.
  try {
    impl->episodes = impl->file.openGroup("episodes");
    for (const std::string& name : group_names(impl->episodes)) {
      if (is_complete(impl->episodes.openGroup(name)))
        ++impl->complete;
      else
        impl->episodes.unlink(name);
    }
    impl->file.flush(H5F_SCOPE_GLOBAL);
  } catch (const H5::Exception&) {
    const QuietCerr quiet;
    (void)impl.release();  // closing a damaged file can crash HDF5
    throw DatasetError(path + ": damaged HDF5 structure, cannot resume it (was it written to a full disk by another tool?)");
  }
  return DatasetWriter(std::move(impl));
}

// What a failed write leaves: the finished episodes, or (none finished in a new
// file) no file at all.
std::string DatasetWriter::kept_note() const {
  if (impl_->created && impl_->complete == 0) return "; nothing is kept: free space and rerun";
  return "; the episodes before it are kept: free space and rerun with --resume";
}

bool DatasetWriter::has(const std::string& name) const { return impl_->episodes.nameExists(name); }
int DatasetWriter::complete_count() const { return impl_->complete; }

void DatasetWriter::write(const EpisodeRecord& r, const std::vector<uint8_t>* observations, int size) {
  // A failed write (a full disk, above all) is one line naming the file; the episode
  // stays without its `complete` mark, so --resume drops and redoes it.
  auto write_episode = [&] {
    const hsize_t T = r.num_steps, S = r.seekers(), H = r.hiders();
    H5::Group g = create_group(impl_->episodes, impl_->episodes.getId(), episode_name(r.setting, r.index));
    write_array(g, "seekers_pose", r.seekers_pose, {T + 1, S, 3});
    write_array(g, "hiders_pose", r.hiders_pose, {T + 1, H, 3});
    write_array(g, "hiders_alive", r.hiders_alive, {T + 1, H});
    write_array(g, "controller", r.controller, {T, S});
    write_array(g, "waypoint", r.waypoint, {T, S, 2});
    if (r.has_rollout()) {
      const hsize_t K = r.rollout_horizons.size();
      write_array(g, "rollout", r.rollout, {T, S, K, 2});
      std::vector<int64_t> horizons(r.rollout_horizons.begin(), r.rollout_horizons.end());
      write_array(g, "rollout_horizons", horizons, {K});
    }
    std::vector<double> obstacles;
    for (const Obstacle& o : r.obstacles)
      for (double v : {double(o.type), o.position.x(), o.position.y(), o.yaw}) obstacles.push_back(v);
    write_array(g, "obstacles", obstacles, {r.obstacles.size(), 4});
    write_attr<uint64_t>(g, "seed", r.seed);
    write_string_attr(g, "setting", r.setting.name());
    write_attr<int64_t>(g, "index", r.index);
    write_attr<int64_t>(g, "num_seekers", r.seekers());
    write_attr<int64_t>(g, "num_hiders", r.hiders());
    write_attr<uint8_t>(g, "success", r.success ? 1 : 0);
    write_attr<int64_t>(g, "num_steps", r.num_steps);
    write_attr<double>(g, "last_capture_s", r.last_capture_s);
    write_attr<int64_t>(g, "interventions", r.interventions);
    write_attr<double>(g, "human_seconds", r.human_seconds);
    write_attr<double>(g, "wall_minutes", r.wall_minutes);
    if (r.truncated) write_attr<uint8_t>(g, "truncated", 1);  // absent: a whole episode
    // A person's inputs and, from the page, who and when (absent for the headless operators).
    if (!r.operator_inputs.empty())
      write_array(g, "operator_inputs", r.operator_inputs, {r.operator_inputs.size() / 5, 5});
    if (!r.participant.empty()) write_string_attr(g, "participant", r.participant);
    if (r.session_minutes >= 0) write_attr<double>(g, "session_minutes", r.session_minutes);
    if (observations) {
      H5::Group obs = create_group(g, g.getId(), "obs");
      const hsize_t px = static_cast<hsize_t>(size);
      hsize_t dims[5] = {T + 1, S, px, px, 4}, chunk[5] = {1, S, px, px, 4};
      H5::DSetCreatPropList plist = dataset_plist();
      plist.setChunk(5, chunk);
      plist.setDeflate(4);
      H5::DataSet ds = obs.createDataSet("seeker_map", H5::PredType::NATIVE_UINT8, H5::DataSpace(5, dims), plist);
      ds.write(observations->data(), H5::PredType::NATIVE_UINT8);
    }
    // Written last: marks the episode as whole.
    write_attr<uint8_t>(g, "complete", 1);
    g.close();
    impl_->file.flush(H5F_SCOPE_GLOBAL);
    ++impl_->complete;
  };
  // HDF5 leaves a file it could not finish writing unreadable: an episode is only
  // started with room for it (and its metadata) left on the device.
  size_t bytes = (r.seekers_pose.size() + r.hiders_pose.size() + r.waypoint.size() + r.rollout.size()) * 4 +
                 r.hiders_alive.size() + r.controller.size() + r.obstacles.size() * 32 + (observations ? observations->size() : 0);
  const size_t needed = 2 * bytes + (1u << 20);
  struct statvfs fs_info {};
  if (::statvfs(impl_->path.c_str(), &fs_info) == 0 &&
      static_cast<size_t>(fs_info.f_bavail) * fs_info.f_frsize < needed) {
    impl_->failed = true;
    throw DatasetError(impl_->path + ": cannot write episode " + episode_name(r.setting, r.index) + ": " +
                       std::strerror(ENOSPC) + " (" + std::to_string(static_cast<size_t>(fs_info.f_bavail) * fs_info.f_frsize >> 10) +
                       " KiB free, about " + std::to_string(needed >> 10) +
                       " KiB needed)" + kept_note());
  }
  const QuietCerr quiet;
  errno = 0;
  try {
    write_episode();
  } catch (const H5::Exception&) {
    const int err = errno;
    impl_->failed = true;
    throw DatasetError(impl_->path + ": cannot write episode " + episode_name(r.setting, r.index) +
                       io_cause(err, " (disk full or the file is damaged)") + kept_note());
  }
}

void DatasetWriter::close() {
  if (!impl_) return;
  const QuietCerr quiet;
  const std::string path = impl_->path;
  errno = 0;
  try {
    impl_->episodes.close();
    impl_->file.close();
  } catch (const H5::Exception&) {
    // HDF5 crashes closing a file a second time after a failed close: the handle is
    // left to the process's exit.
    const int err = errno;
    (void)impl_.release();
    throw DatasetError(path + ": cannot finish writing" + io_cause(err, " (disk full?)") +
                       "; its whole episodes are kept, --resume continues");
  }
  impl_.reset();
}

// ---- reader ----------------------------------------------------------------

struct DatasetReader::Impl {
  std::string path;
  H5::H5File file;
  H5::Group episodes;
  std::string config;
  std::vector<std::string> names;
};

DatasetReader::DatasetReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  H5::Exception::dontPrint();
  const WatchedRead watched(path);
  impl_->path = path;
  impl_->file = open_dataset(path, H5F_ACC_RDONLY);
  try {
    impl_->config = read_string_attr(impl_->file, "config");
    impl_->episodes = impl_->file.openGroup("episodes");
    for (const std::string& name : group_names(impl_->episodes))
      if (is_complete(impl_->episodes.openGroup(name))) impl_->names.push_back(name);
  } catch (const H5::Exception&) {
    throw DatasetError(path + ": corrupt hns dataset (cannot list episodes)");
  }
}

DatasetReader::~DatasetReader() = default;
DatasetReader::DatasetReader(DatasetReader&&) noexcept = default;

const std::string& DatasetReader::config_yaml() const { return impl_->config; }
const std::vector<std::string>& DatasetReader::episodes() const { return impl_->names; }

EpisodeRecord DatasetReader::read(const std::string& name) const {
  const WatchedRead watched(impl_->path);
  EpisodeRecord r;
  try {
    H5::Group g = impl_->episodes.openGroup(name);
    r.seed = read_attr<uint64_t>(g, "seed");
    r.setting = parse_setting(read_string_attr(g, "setting"));
    r.index = static_cast<int>(read_attr<int64_t>(g, "index"));
    r.success = read_attr<uint8_t>(g, "success") != 0;
    const auto steps = read_attr<int64_t>(g, "num_steps");
    if (steps < 0 || steps > 10000000) throw DatasetError("num_steps " + std::to_string(steps) + " is out of range");
    r.num_steps = static_cast<int>(steps);
    r.last_capture_s = read_attr<double>(g, "last_capture_s");
    r.interventions = static_cast<int>(read_attr<int64_t>(g, "interventions"));
    r.human_seconds = read_attr<double>(g, "human_seconds");
    r.wall_minutes = read_attr<double>(g, "wall_minutes");
    r.truncated = g.attrExists("truncated") && read_attr<uint8_t>(g, "truncated") != 0;
    if (g.attrExists("participant")) r.participant = read_string_attr(g, "participant");
    if (g.attrExists("session_minutes")) r.session_minutes = read_attr<double>(g, "session_minutes");
    const size_t T = r.num_steps, S = r.seekers(), H = r.hiders();
    r.seekers_pose = read_array<float>(g, "seekers_pose", (T + 1) * S * 3);
    r.hiders_pose = read_array<float>(g, "hiders_pose", (T + 1) * H * 3);
    r.hiders_alive = read_array<uint8_t>(g, "hiders_alive", (T + 1) * H);
    r.controller = read_array<uint8_t>(g, "controller", T * S);
    r.waypoint = read_array<float>(g, "waypoint", T * S * 2);
    if (g.nameExists("rollout_horizons")) {
      const H5::DataSet hs = g.openDataSet("rollout_horizons");
      const auto K = static_cast<size_t>(hs.getSpace().getSimpleExtentNpoints());
      for (int64_t h : read_array<int64_t>(g, "rollout_horizons", K)) r.rollout_horizons.push_back(static_cast<int>(h));
      r.rollout = read_array<float>(g, "rollout", T * S * K * 2);
    }
    if (g.nameExists("operator_inputs")) {
      const auto n = static_cast<size_t>(g.openDataSet("operator_inputs").getSpace().getSimpleExtentNpoints());
      if (n % 5 != 0) throw DatasetError("dataset 'operator_inputs' has " + std::to_string(n) + " values, not rows of 5");
      r.operator_inputs = read_array<int32_t>(g, "operator_inputs", n);
    }
    H5::DataSet obs = g.openDataSet("obstacles");
    const auto points = static_cast<size_t>(obs.getSpace().getSimpleExtentNpoints());
    if (points % 4 != 0) throw DatasetError("dataset 'obstacles' has " + std::to_string(points) + " values, not rows of 4");
    const auto values = read_array<double>(g, "obstacles", points);
    for (size_t k = 0; k < points / 4; ++k) {
      const double type = values[4 * k];
      if (type != std::floor(type) || type < 0 || type > static_cast<double>(ObstacleType::Cross))
        throw DatasetError("obstacle " + std::to_string(k) + " has an unknown type " + std::to_string(type));
      r.obstacles.push_back({static_cast<ObstacleType>(int(type)), Vec2(values[4 * k + 1], values[4 * k + 2]),
                             values[4 * k + 3]});
    }
    // Poses and obstacles drive the physics and the maps: a NaN or inf is corruption.
    auto finite = [](const auto& v) { return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }); };
    if (!finite(r.seekers_pose) || !finite(r.hiders_pose)) throw DatasetError("a pose is NaN or infinite");
    if (!finite(values)) throw DatasetError("an obstacle coordinate is NaN or infinite");
  } catch (const H5::Exception&) {
    throw DatasetError(impl_->path + ": episode '" + name + "' is missing or corrupt");
  } catch (const DatasetError& e) {
    throw DatasetError(impl_->path + ": episode '" + name + "': " + e.what());
  } catch (const std::invalid_argument& e) {
    throw DatasetError(impl_->path + ": episode '" + name + "': " + e.what());
  }
  return r;
}

}  // namespace hns
