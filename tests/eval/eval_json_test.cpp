// The eval JSON as a format: what to_json writes, read_eval_json reads back (the
// metadata of format version 2 included); old files read as version 1; a corrupt
// file or a newer version is one clear line naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../scratch.hpp"
#include "hns/config/config.hpp"
#include "hns/eval/evaluate.hpp"
#include "hns/util/files.hpp"
#include "hns/util/hash.hpp"

namespace hns {
namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) { return (test_scratch_folder("hns_eval_json_") / name).string(); }

// A mixed 3v3 team's result with two seeds of two episodes; the first episode of each
// seed has collaboration figures, the second a spread only.
EvalResult mixed_result() {
  EvalResult r;
  r.setting = parse_setting("3v3");
  r.policy = "heuristic+il-long";
  r.team = "1+2";
  r.precision = ActPrecision::Bf16;
  r.first_seed = 1000;
  r.episodes_per_seed = 2;
  r.policies = std::vector<EvalPolicy>{{"heuristic", "heuristic", {}, {}, {}},
                                       {"il-long", "runs/a", "il-long", 7, "0123456789abcdef"}};
  for (int k = 0; k < 2; ++k) {
    std::vector<EpisodeOutcome> outcomes{{0, true, 12.5, 0, 0, 10.0 + k, 120.0, 40, 10},
                                         {1, k == 0, k == 0 ? 30.0 : -1.0, 0, 0, 20.0, std::nullopt, 60, 0}};
    r.seeds.push_back(summarise_seed(1000 + k, outcomes));
  }
  summarise_seeds(r);
  return r;
}

// The one line an error gives.
std::string error_of(const std::string& path) {
  try {
    read_eval_json(path);
  } catch (const EvalFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(EvalJson, WhatIsWrittenReadsBack) {
  const EvalResult r = mixed_result();
  const std::string path = scratch("mixed.json"), yaml = to_yaml(Config{});
  write_file_atomically(path, to_json(r, yaml));
  const EvalReport back = read_eval_json(path);
  EXPECT_EQ(back.format_version, kEvalFormatVersion);
  EXPECT_EQ(back.result.setting.name(), "3v3");
  EXPECT_EQ(back.result.policy, r.policy);
  EXPECT_EQ(back.result.team, "1+2");
  EXPECT_EQ(back.result.precision, ActPrecision::Bf16);
  EXPECT_EQ(back.result.first_seed, 1000);
  EXPECT_EQ(back.result.episodes_per_seed, 2);
  ASSERT_TRUE(back.result.policies.has_value());
  EXPECT_EQ(*back.result.policies, *r.policies);
  EXPECT_FALSE(back.result.policies->at(0).config_digest.has_value());  // the heuristic: name and run only
  ASSERT_EQ(back.result.seeds.size(), 2u);
  EXPECT_DOUBLE_EQ(back.result.seeds[1].success_rate, 0.5);
  EXPECT_DOUBLE_EQ(back.result.success_mean, r.success_mean);
  ASSERT_EQ(back.episodes.size(), 4u);
  EXPECT_EQ(back.episodes[3].first, 1001);
  EXPECT_EQ(back.episodes[3].second.episode, 1);
  EXPECT_FALSE(back.episodes[3].second.success);
  EXPECT_EQ(back.config_yaml, yaml);
  // The collaboration figures, per episode (null where none), per seed and overall.
  EXPECT_EQ(back.episodes[2].second.spread_m, 11.0);
  EXPECT_EQ(back.episodes[2].second.close_in_deg, 120.0);
  EXPECT_FALSE(back.episodes[3].second.close_in_deg.has_value());
  EXPECT_EQ(back.episodes[3].second.seen_steps, 60);
  EXPECT_EQ(back.episodes[2].second.clustered_steps, 10);
  EXPECT_DOUBLE_EQ(*back.result.seeds[1].collaboration.spread_m, 15.5);
  EXPECT_DOUBLE_EQ(*back.result.seeds[1].collaboration.close_in_deg, 120.0);
  EXPECT_DOUBLE_EQ(*back.result.collaboration.spread_m, 15.25);
  EXPECT_DOUBLE_EQ(*back.result.collaboration.clustered_share, 20.0 / 200.0);
  EXPECT_NE(read_file(path).value().find("\"close_in_deg\": null"), std::string::npos);
  // The format's name and version open the file.
  EXPECT_EQ(read_file(path).value().rfind("{\n  \"format\": \"hns-eval\",\n  \"format_version\": 2,", 0), 0u);
}

// A file from before the format version: version 1, the new fields absent.
TEST(EvalJson, AFileWithoutAVersionIsVersionOne) {
  const std::string path = scratch("old.json");
  write_file_atomically(path, R"({"setting": "2v1", "policy": "heuristic", "team": "single",
    "seeds": [{"seed": 1000, "episodes": 1, "success_rate": 1.0, "mean_last_capture_s": 4.0}],
    "success_mean": 1.0, "success_std": 0.0,
    "episodes": [{"seed": 1000, "episode": 0, "success": true, "last_capture_s": 4.0}], "config": "{}"})");
  const EvalReport back = read_eval_json(path);
  EXPECT_EQ(back.format_version, 1);
  EXPECT_EQ(back.result.setting.name(), "2v1");
  EXPECT_FALSE(back.result.precision.has_value());
  EXPECT_FALSE(back.result.first_seed.has_value());
  EXPECT_FALSE(back.result.policies.has_value());
  ASSERT_EQ(back.episodes.size(), 1u);
  // Nor the collaboration figures (files before them).
  EXPECT_FALSE(back.episodes[0].second.spread_m.has_value());
  EXPECT_FALSE(back.episodes[0].second.close_in_deg.has_value());
  EXPECT_EQ(back.episodes[0].second.seen_steps, 0);
  EXPECT_FALSE(back.result.seeds[0].collaboration.spread_m.has_value());
  EXPECT_FALSE(back.result.collaboration.close_in_deg.has_value());
  EXPECT_FALSE(back.result.collaboration.clustered_share.has_value());
}

// Every committed game (results/*/games/) was written before the collaboration figures:
// each still reads, without them.
TEST(EvalJson, CommittedGamesWithoutTheCollaborationFiguresRead) {
  int read = 0;
  for (const auto& study : fs::directory_iterator(fs::path(HNS_SOURCE_DIR) / "results")) {
    if (!fs::is_directory(study.path() / "games")) continue;
    for (const auto& game : fs::directory_iterator(study.path() / "games")) {
      if (game.path().extension() != ".json") continue;
      const EvalReport back = read_eval_json(game.path().string());
      EXPECT_FALSE(back.episodes.empty()) << game.path();
      ++read;
    }
  }
  EXPECT_GT(read, 0);
}

// Means skip the episodes without a figure; the clustered share pools every seen step.
TEST(EvalJson, CollaborationMeansSkipEpisodesWithoutTheFigure) {
  std::vector<EpisodeOutcome> outcomes(3);
  outcomes[0].spread_m = 10.0, outcomes[0].seen_steps = 10, outcomes[0].clustered_steps = 10;
  outcomes[1].spread_m = 20.0, outcomes[1].close_in_deg = 90.0, outcomes[1].seen_steps = 30;
  const CollaborationSummary c = summarise_collaboration(outcomes);
  EXPECT_DOUBLE_EQ(*c.spread_m, 15.0);
  EXPECT_DOUBLE_EQ(*c.close_in_deg, 90.0);
  EXPECT_DOUBLE_EQ(*c.clustered_share, 0.25);
  const CollaborationSummary none = summarise_collaboration({EpisodeOutcome{}});
  EXPECT_FALSE(none.spread_m || none.close_in_deg || none.clustered_share);
}

TEST(EvalJson, ACorruptFileOrANewerVersionIsOneLineNamingTheFile) {
  const std::string corrupt = scratch("corrupt.json"), newer = scratch("newer.json");
  write_file_atomically(corrupt, "{\"setting\": \"3v3\", \"poli");
  std::string text = to_json(mixed_result(), "{}");
  text.replace(text.find("\"format_version\": 2"), 19, "\"format_version\": 99");
  write_file_atomically(newer, text);
  for (const std::string& path : {corrupt, newer, scratch("absent.json")}) {
    const std::string error = error_of(path);
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  EXPECT_NE(error_of(newer).find("format_version 99"), std::string::npos) << error_of(newer);
}

// A policy given as a checkpoint reports its run folder's config: its method, seed
// and the digest of its config.yaml's bytes.
TEST(EvalJson, APolicyReportsItsRunsConfig) {
  const fs::path run = scratch("run");
  fs::create_directories(run / "stages" / "il-long");
  Config cfg;
  cfg.train.method = Method::IlLong;
  cfg.train.seed = 5;
  const std::string yaml = to_yaml(cfg);
  write_file_atomically((run / "config.yaml").string(), yaml);
  TeamSpec team;
  const std::string checkpoint = (run / "stages" / "il-long" / "best.pt").string();
  team.members = {{"a", run.string()}, {"b", checkpoint}, {"a", run.string()}, {"heuristic", "heuristic"}};
  const std::vector<EvalPolicy> policies = eval_policies(team);
  ASSERT_EQ(policies.size(), 3u);  // distinct, in team order
  char digest[17];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(fnv1a(yaml)));
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(policies[k].method, "il-long");
    EXPECT_EQ(policies[k].train_seed, 5);
    EXPECT_EQ(policies[k].config_digest, std::string(digest));
  }
  EXPECT_EQ(policies[1].run, checkpoint);
  EXPECT_EQ(policies[2], (EvalPolicy{"heuristic", "heuristic", {}, {}, {}}));
}

}  // namespace
}  // namespace hns
