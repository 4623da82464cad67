// The hns dataset: round trip, byte-identical collects, resume after a kill.
#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../scratch.hpp"
#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"
#include "hns/policy/episode.hpp"

namespace fs = std::filesystem;

namespace hns {
namespace {

std::string temp_path(const std::string& name) {
  return (test_scratch_folder("hns_test_") / name).string();
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Config small_config(int episodes) {
  Config cfg;
  cfg.collect.settings = "2v1,3v3";
  cfg.collect.episodes = episodes;
  cfg.collect.seed = 3;
  cfg.sim.time.episode_seconds = 20.0;  // keeps the test fast
  cfg.run.jobs = 2;
  return cfg;
}

void expect_same_record(const EpisodeRecord& a, const EpisodeRecord& b) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.setting, b.setting);
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.num_steps, b.num_steps);
  EXPECT_EQ(a.seekers_pose, b.seekers_pose);
  EXPECT_EQ(a.hiders_pose, b.hiders_pose);
  EXPECT_EQ(a.hiders_alive, b.hiders_alive);
  EXPECT_EQ(a.controller, b.controller);
  ASSERT_EQ(a.waypoint.size(), b.waypoint.size());
  for (size_t i = 0; i < a.waypoint.size(); ++i)
    EXPECT_TRUE(a.waypoint[i] == b.waypoint[i] || (std::isnan(a.waypoint[i]) && std::isnan(b.waypoint[i])));
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].type, b.obstacles[i].type);
    EXPECT_EQ(a.obstacles[i].position, b.obstacles[i].position);
    EXPECT_EQ(a.obstacles[i].yaw, b.obstacles[i].yaw);
  }
}

TEST(Dataset, RoundTripKeepsEveryField) {
  const SimConfig sim;
  EpisodeRecord r = run_heuristic_episode(sim, {3, 2}, 12345, 7);
  r.controller[4] = 1;  // pretend a human drove seeker 1 at step 1
  r.waypoint[8] = 3.5f;
  r.waypoint[9] = -2.0f;
  r.interventions = 2;
  r.human_seconds = 1.4;
  const std::string path = temp_path("roundtrip.h5");
  {
    auto writer = DatasetWriter::create(path, "config: 1\n");
    writer.write(r);
  }
  DatasetReader reader(path);
  EXPECT_EQ(reader.config_yaml(), "config: 1\n");
  ASSERT_EQ(reader.episodes(), std::vector<std::string>{"3v2_000007"});
  const EpisodeRecord back = reader.read(0);
  expect_same_record(r, back);
  EXPECT_EQ(back.interventions, 2);
  EXPECT_DOUBLE_EQ(back.human_seconds, 1.4);
  EXPECT_EQ(back.last_capture_s, r.last_capture_s);
}

TEST(Dataset, RolloutLabelsRoundTripAndPlainEpisodesHaveNone) {
  const SimConfig sim;
  Episode episode(sim, {2, 2}, 99, 3);
  episode.label_rollouts({1, 5});
  for (int k = 0; k < 30; ++k) episode.step();
  const EpisodeRecord r = episode.finish();
  const std::string path = temp_path("rollout.h5");
  {
    auto writer = DatasetWriter::create(path, "config: 1\n");
    writer.write(r);
    writer.write(run_heuristic_episode(sim, {2, 2}, 100, 4));
  }
  DatasetReader reader(path);
  const EpisodeRecord back = reader.read(0), plain = reader.read(1);
  expect_same_record(r, back);
  EXPECT_EQ(back.rollout_horizons, (std::vector<int>{1, 5}));
  EXPECT_EQ(back.rollout, r.rollout);
  EXPECT_EQ(back.rollout.size(), 30u * 2 * 2 * 2);
  EXPECT_FALSE(plain.has_rollout());
  EXPECT_TRUE(plain.rollout.empty());
}

TEST(Dataset, SameSeedGivesByteIdenticalFiles) {
  const Config cfg = small_config(3);
  const std::string a = temp_path("a.h5"), b = temp_path("b.h5");
  collect(cfg, a, false);
  Config one_thread = cfg;
  one_thread.run.jobs = 1;
  collect(one_thread, b, false);
  // run.jobs is part of the stored config, so compare contents, then bytes for equal configs.
  {
    DatasetReader ra(a), rb(b);
    ASSERT_EQ(ra.episodes(), rb.episodes());
    for (size_t i = 0; i < ra.episodes().size(); ++i) expect_same_record(ra.read(i), rb.read(i));
  }
  collect(cfg, b, false);
  EXPECT_EQ(file_bytes(a), file_bytes(b));
}

TEST(Dataset, ResumeAfterAKillGivesTheUninterruptedContent) {
  const Config cfg = small_config(4);
  const std::string full = temp_path("full.h5"), killed = temp_path("killed.h5");
  collect(cfg, full, false);
  // A run killed while writing its 3rd episode: two whole episodes and a partial group.
  {
    DatasetReader source(full);
    auto writer = DatasetWriter::create(killed, to_yaml(cfg));
    writer.write(source.read(0));
    writer.write(source.read(1));
  }
  {
    H5::H5File f(killed, H5F_ACC_RDWR);
    f.openGroup("episodes").createGroup("2v1_000002");  // no `complete` attribute
  }
  EXPECT_EQ(DatasetReader(killed).episodes().size(), 2u);  // the partial one is not listed
  const CollectSummary s = collect(cfg, killed, true);
  EXPECT_EQ(s.skipped, 2);
  EXPECT_EQ(s.written, 6);
  DatasetReader ra(full), rb(killed);
  ASSERT_EQ(ra.episodes(), rb.episodes());
  for (size_t i = 0; i < ra.episodes().size(); ++i) expect_same_record(ra.read(i), rb.read(i));
}

// Threads and the episode count may change on --resume: the dataset is extended to
// what one run with the final count writes, and says so in its config.
TEST(Dataset, ResumeMayExtendTheDatasetAndChangeThreads) {
  const std::string full = temp_path("ext_full.h5"), grown = temp_path("ext_grown.h5");
  collect(small_config(2), full, false);
  collect(small_config(1), grown, false);
  Config more = small_config(2);
  more.run.jobs = 1;
  const CollectSummary s = collect(more, grown, true);
  EXPECT_EQ(s.skipped, 2);
  EXPECT_EQ(s.written, 2);
  DatasetReader ra(full), rb(grown);
  ASSERT_EQ(ra.episodes(), rb.episodes());
  for (size_t i = 0; i < ra.episodes().size(); ++i) expect_same_record(ra.read(i), rb.read(i));
  EXPECT_EQ(rb.config_yaml(), to_yaml(more));
}

TEST(Dataset, ResumeRefusesAnotherConfigOrAForeignFile) {
  const std::string path = temp_path("cfg.h5");
  collect(small_config(1), path, false);
  Config other = small_config(1);
  other.collect.seed = 4;
  try {
    DatasetWriter::resume(path, to_yaml(other));
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("collect.seed: 3 in the file, 4 now"), std::string::npos) << e.what();
  }
  const std::string text = temp_path("notes.h5");
  std::ofstream(text) << "not hdf5";
  EXPECT_THROW(DatasetWriter::resume(text, "x"), DatasetError);
  EXPECT_THROW(DatasetReader(temp_path("missing.h5")), DatasetError);
  EXPECT_EQ(file_bytes(text), "not hdf5");
}

TEST(Dataset, RejectsAnHdf5FileThatIsNotAnHnsDataset) {
  const std::string path = temp_path("foreign.h5");
  { H5::H5File f(path, H5F_ACC_TRUNC); }
  try {
    DatasetReader reader(path);
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("not an hns dataset"), std::string::npos);
  }
}

// The error a reader gives for a dataset, or "" when it reads.
std::string read_error(const std::string& path) {
  try {
    DatasetReader reader(path);
    for (const auto& name : reader.episodes()) reader.read(name);
  } catch (const DatasetError& e) {
    return e.what();
  }
  return "";
}

// Overwrites one value of an episode's array in place.
template <class T>
void poke(const std::string& path, const std::string& array, T value) {
  H5::H5File f(path, H5F_ACC_RDWR);
  H5::Group episodes = f.openGroup("episodes");
  H5::DataSet ds = episodes.openGroup(episodes.getObjnameByIdx(0)).openDataSet(array);
  std::vector<T> data(static_cast<size_t>(ds.getSpace().getSimpleExtentNpoints()));
  const H5::PredType type = std::is_same_v<T, float> ? H5::PredType::NATIVE_FLOAT : H5::PredType::NATIVE_DOUBLE;
  ds.read(data.data(), type);
  data[0] = value;
  ds.write(data.data(), type);
}

TEST(Dataset, CorruptEpisodesAreNamedErrors) {
  Config cfg = small_config(1);
  cfg.collect.settings = "2v1";
  const std::string good = temp_path("good.h5");
  collect(cfg, good, false);
  ASSERT_EQ(read_error(good), "");
  auto corrupted = [&](const std::string& name) {
    const std::string path = temp_path(name);
    fs::copy_file(good, path, fs::copy_options::overwrite_existing);
    return path;
  };
  const std::string nan_pose = corrupted("nan_pose.h5");
  poke<float>(nan_pose, "seekers_pose", std::nanf(""));
  EXPECT_NE(read_error(nan_pose).find("2v1_000000': a pose is NaN"), std::string::npos) << read_error(nan_pose);
  const std::string bad_type = corrupted("bad_type.h5");
  poke<double>(bad_type, "obstacles", 7.0);
  EXPECT_NE(read_error(bad_type).find("unknown type"), std::string::npos) << read_error(bad_type);
  const std::string no_episodes = corrupted("no_episodes.h5");
  {
    H5::H5File f(no_episodes, H5F_ACC_RDWR);
    f.unlink("episodes");
  }
  EXPECT_NE(read_error(no_episodes).find("no_episodes.h5: corrupt"), std::string::npos) << read_error(no_episodes);
}

}  // namespace
}  // namespace hns
