// Sharded collect and eval (--shard K/N) joined by `hns merge`: the one-process
// dataset (names, attributes, arrays byte for byte) and the one-run JSON.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../scratch.hpp"
#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSmoke = std::string(HNS_SOURCE_DIR) + "/configs/profiles/smoke.yaml";

fs::path scratch() {
  return hns::test_scratch_folder("hns_shard_");
}

struct Run {
  int status = 0;
  std::string err;
};

Run hns(const std::string& args) {
  const std::string err = (scratch() / "err.txt").string();
  const int raw = std::system((std::string(HNS_BINARY) + " " + args + " > /dev/null 2> " + err).c_str());
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  return {WEXITSTATUS(raw), s.str()};
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class T> bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_same_episode(const hns::EpisodeRecord& a, const hns::EpisodeRecord& b, const std::string& name) {
  EXPECT_EQ(a.seed, b.seed) << name;
  EXPECT_EQ(a.setting.name(), b.setting.name()) << name;
  EXPECT_EQ(a.index, b.index) << name;
  EXPECT_EQ(a.success, b.success) << name;
  EXPECT_EQ(a.num_steps, b.num_steps) << name;
  EXPECT_EQ(a.last_capture_s, b.last_capture_s) << name;
  EXPECT_EQ(a.interventions, b.interventions) << name;
  EXPECT_EQ(a.human_seconds, b.human_seconds) << name;
  EXPECT_EQ(a.wall_minutes, b.wall_minutes) << name;
  EXPECT_EQ(a.truncated, b.truncated) << name;
  EXPECT_TRUE(same_bytes(a.seekers_pose, b.seekers_pose)) << name;
  EXPECT_TRUE(same_bytes(a.hiders_pose, b.hiders_pose)) << name;
  EXPECT_TRUE(same_bytes(a.hiders_alive, b.hiders_alive)) << name;
  EXPECT_TRUE(same_bytes(a.controller, b.controller)) << name;
  EXPECT_TRUE(same_bytes(a.waypoint, b.waypoint)) << name;  // NaNs included
  EXPECT_TRUE(same_bytes(a.rollout, b.rollout)) << name;
  EXPECT_TRUE(same_bytes(a.rollout_horizons, b.rollout_horizons)) << name;
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size()) << name;
  for (size_t k = 0; k < a.obstacles.size(); ++k) {
    EXPECT_EQ(a.obstacles[k].type, b.obstacles[k].type) << name;
    EXPECT_EQ(a.obstacles[k].position.x(), b.obstacles[k].position.x()) << name;
    EXPECT_EQ(a.obstacles[k].position.y(), b.obstacles[k].position.y()) << name;
    EXPECT_EQ(a.obstacles[k].yaw, b.obstacles[k].yaw) << name;
  }
}

const std::string kCollect = "collect --config " + kSmoke + " --settings 3v3,2v1 --episodes 3 --jobs 2";

// A shard's size, as the progress bars count it, is its positions counted one by one.
TEST(Shards, SizeIsTheCountOfItsPositions) {
  for (int count = 1; count <= 5; ++count)
    for (int index = 0; index < count; ++index)
      for (long total = 0; total <= 20; ++total) {
        const hns::Shard shard{index, count};
        long mine = 0;
        for (long p = 0; p < total; ++p) mine += shard.contains(p);
        EXPECT_EQ(shard.size_of(total), mine) << index << "/" << count << " of " << total;
      }
}

TEST(Shards, CollectShardsMergeIntoTheOneProcessDataset) {
  const fs::path dir = scratch();
  const std::string one = (dir / "one.h5").string(), a = (dir / "a.h5").string(), b = (dir / "b.h5").string(),
                    merged = (dir / "merged.h5").string();
  ASSERT_EQ(hns(kCollect + " --out " + one).status, 0);
  ASSERT_EQ(hns(kCollect + " --shard 0/2 --out " + a).status, 0);
  ASSERT_EQ(hns(kCollect + " --shard 1/2 --out " + b).status, 0);
  // Positions 0..5 run 3v3 then 2v1: shard 0 holds positions 0, 2, 4.
  EXPECT_EQ(hns::DatasetReader(a).episodes(), (std::vector<std::string>{"2v1_000001", "3v3_000000", "3v3_000002"}));
  ASSERT_EQ(hns("merge " + b + " " + a + " --out " + merged).status, 0);

  const hns::DatasetReader single(one), joined(merged);
  EXPECT_EQ(single.config_yaml(), joined.config_yaml());
  ASSERT_EQ(single.episodes(), joined.episodes());
  for (const auto& name : single.episodes()) expect_same_episode(single.read(name), joined.read(name), name);
}

TEST(Shards, EvalPartsMergeIntoTheOneRunJsonByteForByte) {
  const fs::path dir = scratch();
  const std::string eval = "eval --config " + kSmoke + " --setting 2v1 --seeds 2 --episodes 3 --out ";
  ASSERT_EQ(hns(eval + (dir / "one.json").string()).status, 0);
  std::string parts;
  for (int k = 0; k < 3; ++k) {
    const std::string part = (dir / ("part" + std::to_string(k) + ".json")).string();
    ASSERT_EQ(hns(eval + part + " --shard " + std::to_string(k) + "/3").status, 0);
    EXPECT_NE(read_text(part).find("\"shard\": \"" + std::to_string(k) + "/3\""), std::string::npos);
    parts = part + " " + parts;  // any order
  }
  ASSERT_EQ(hns("merge " + parts + "--out " + (dir / "merged.json").string()).status, 0);
  EXPECT_EQ(read_text(dir / "one.json"), read_text(dir / "merged.json"));
  EXPECT_NE(read_text(dir / "one.json").find("\"episodes\": ["), std::string::npos);
  EXPECT_NE(read_text(dir / "merged.json").find("\"mean_spread_m\": "), std::string::npos);  // carried
}

void expect_one_line_error(const Run& r, const std::string& fragment) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

TEST(Shards, MergeRefusesOverlapsOtherConfigsAndMissingParts) {
  const fs::path dir = scratch();
  const std::string a = (dir / "ra.h5").string(), copy = (dir / "ra_copy.h5").string(), other = (dir / "rother.h5").string();
  ASSERT_EQ(hns(kCollect + " --shard 0/2 --out " + a).status, 0);
  fs::copy_file(a, copy, fs::copy_options::overwrite_existing);
  ASSERT_EQ(hns(kCollect + " --shard 1/2 --seed 9 --out " + other).status, 0);
  const std::string out = (dir / "refused.h5").string();
  expect_one_line_error(hns("merge " + a + " " + copy + " --out " + out), "is also in");
  expect_one_line_error(hns("merge " + a + " " + other + " --out " + out), "another config");
  expect_one_line_error(hns("merge " + a + " " + (dir / "x.json").string() + " --out " + out), "all .h5");
  expect_one_line_error(hns("merge " + a + " --out " + a), "");
  EXPECT_FALSE(fs::exists(out));
  for (const char* bad : {"2/2", "1", "a/b", "-1/3", "1/0"})
    expect_one_line_error(hns(kCollect + " --shard " + std::string(bad) + " --out " + out), "--shard");
  // An eval part alone leaves episodes out.
  const std::string part = (dir / "alone.json").string();
  ASSERT_EQ(hns("eval --config " + kSmoke + " --setting 2v1 --seeds 1 --episodes 2 --shard 0/2 --out " + part).status, 0);
  expect_one_line_error(hns("merge " + part + " --out " + (dir / "r.json").string()), "a shard is missing");
  EXPECT_FALSE(fs::exists(dir / "r.json"));
}

// eval --save-rollouts: every evaluated episode, in seed then episode order, with
// the outcome the JSON gives it.
TEST(Rollouts, EvalSavesEveryEpisodeItScores) {
  const fs::path dir = scratch();
  const std::string json = (dir / "scored.json").string(), data = (dir / "rollouts.h5").string();
  ASSERT_EQ(hns("eval --config " + kSmoke + " --setting 2v1 --seeds 2 --episodes 3 --out " + json + " --save-rollouts " + data)
                .status,
            0);
  const hns::DatasetReader reader(data);
  ASSERT_EQ(reader.episodes().size(), 6u);
  const std::string text = read_text(json);
  for (size_t k = 0; k < 6; ++k) {
    const hns::EpisodeRecord r = reader.read(k);
    EXPECT_EQ(r.index, static_cast<int>(k));
    const std::string entry = "\"seed\": " + std::to_string(1000 + k / 3) + ",\n      \"episode\": " +
                              std::to_string(k % 3) + ",\n      \"success\": " + (r.success ? "true" : "false");
    EXPECT_NE(text.find(entry), std::string::npos) << entry;
  }
  EXPECT_FALSE(fs::exists(data + ".partial"));
  // An existing file is kept without --overwrite.
  expect_one_line_error(hns("eval --config " + kSmoke + " --setting 2v1 --seeds 1 --episodes 1 --save-rollouts " + data),
                        "--overwrite");
  EXPECT_EQ(hns::DatasetReader(data).episodes().size(), 6u);
}

// --config repeated: the files compose in order (later keys win), then overrides.
TEST(ConfigFiles, SeveralComposeInOrderThenTheOverrides) {
  const fs::path dir = scratch();
  std::ofstream(dir / "first.yaml") << "train:\n  lr: 0.002\n  batch: 64\n";
  std::ofstream(dir / "second.yaml") << "train:\n  batch: 32\n";
  const std::string text = (dir / "composed.txt").string();
  ASSERT_EQ(std::system((std::string(HNS_BINARY) + " config --config " + (dir / "first.yaml").string() + " --config " +
                         (dir / "second.yaml").string() + " train.epochs=3 > " + text)
                            .c_str()),
            0);
  const std::string out = read_text(text);
  EXPECT_NE(out.find("  lr: 0.002"), std::string::npos) << out;
  EXPECT_NE(out.find("  batch: 32"), std::string::npos) << out;
  EXPECT_NE(out.find("  epochs: 3"), std::string::npos) << out;
  expect_one_line_error(hns("config --config " + (dir / "first.yaml").string() + " --config " + (dir / "none.yaml").string()),
                        "none.yaml");
}

// hns info on a dataset: episodes and successes per setting, one line each.
TEST(Info, ADatasetIsSummarisedPerSetting) {
  const fs::path dir = scratch();
  const std::string data = (dir / "info.h5").string(), text = (dir / "info.txt").string();
  ASSERT_EQ(hns(kCollect + " --out " + data).status, 0);
  ASSERT_EQ(std::system((std::string(HNS_BINARY) + " info " + data + " > " + text).c_str()), 0);
  const std::string out = read_text(text);
  EXPECT_NE(out.find("  2v1        3 episodes"), std::string::npos) << out;
  EXPECT_NE(out.find("  3v3        3 episodes"), std::string::npos) << out;
  EXPECT_NE(out.find("  all        6 episodes"), std::string::npos) << out;
  expect_one_line_error(hns("info " + (dir / "nothing.h5").string()), "no such file");
  expect_one_line_error(hns("info " + text), "not");
}

}  // namespace
