// The config: one field list drives parsing, printing and the schema.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "hns/config/compare.hpp"
#include "hns/config/config.hpp"

namespace hns {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string error_of(const std::string& yaml) {
  Config cfg;
  try {
    apply_yaml(cfg, yaml, "exp.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreTheSpecNumbers) {
  const Config cfg;
  EXPECT_EQ(cfg.sim.arena.half_size, 25.0);
  EXPECT_EQ(cfg.sim.agents.radius, 0.75);
  EXPECT_EQ(cfg.sim.agents.seeker_speed, 5.0);
  EXPECT_EQ(cfg.sim.agents.hider_speed, 8.0);
  EXPECT_EQ(cfg.sim.time.physics_hz, 50);
  EXPECT_EQ(cfg.sim.time.decision_every, 10);
  EXPECT_EQ(cfg.sim.time.episode_seconds, 120.0);
  EXPECT_EQ(cfg.sim.seeker.detect_half_size, 16.0);
  EXPECT_EQ(cfg.sim.hider.sense_radius, 10.0);
  EXPECT_EQ(cfg.sim.navigator.arrive, 0.76);
}

TEST(Config, ShippedDefaultFileMatchesTheStruct) {
  // configs/default.yaml is `hns config` output; regenerate it with
  // `hns config > configs/default.yaml` after changing a field.
  EXPECT_EQ(read_file(std::string(HNS_SOURCE_DIR) + "/configs/default.yaml"), to_yaml(Config{}));
}

TEST(Config, YamlRoundTripKeepsEveryField) {
  Config changed;
  changed.sim.agents.hider_speed = 7.25;
  changed.sim.obstacles.placement = ObstaclePlacement::Uniform;
  changed.sim.seeker.occlusion = true;
  changed.collect.settings = "2v1,3v3";
  Config back;
  apply_yaml(back, to_yaml(changed), "round-trip");
  EXPECT_EQ(to_yaml(back), to_yaml(changed));
  EXPECT_EQ(back.sim.agents.hider_speed, 7.25);
  EXPECT_TRUE(back.sim.seeker.occlusion);
}

TEST(Config, SchemaListsEveryLeafOnce) {
  const auto schema = config_schema();
  std::set<std::string> paths;
  for (const auto& f : schema) {
    EXPECT_TRUE(paths.insert(f.path).second) << f.path;
    EXPECT_FALSE(f.doc.empty()) << f.path;
  }
  EXPECT_TRUE(paths.count("sim.agents.capture_distance"));
  EXPECT_TRUE(paths.count("eval.first_seed"));
}

TEST(Config, UnknownKeyNamesKeyAndFile) {
  EXPECT_EQ(error_of("sim:\n  agents:\n    sped: 3\n"), "exp.yaml: unknown key 'sim.agents.sped'");
}

TEST(Config, AKeyThatIsNotANameIsAConfigError) {
  EXPECT_EQ(error_of("train:\n  ? [a, b]\n  : 3\n"), "exp.yaml: a key under 'train' is not a plain name");
  EXPECT_EQ(error_of("? {a: 1}\n: 3\n"), "exp.yaml: a key at the top level is not a plain name");
}

TEST(Config, AKeyWrittenTwiceNamesKeyFileAndLine) {
  EXPECT_EQ(error_of("train:\n  epochs: 5\n  lr: 0.1\n  epochs: 7\n"),
            "exp.yaml: key 'train.epochs' is written twice (again at line 4)");
  EXPECT_EQ(error_of("observation:\n  size: 48\nobservation:\n  size: 32\n"),
            "exp.yaml: key 'observation' is written twice (again at line 3)");
}

TEST(Config, WrongTypeNamesKey) {
  const std::string e = error_of("sim:\n  agents:\n    hider_speed: fast\n");
  EXPECT_NE(e.find("exp.yaml: key 'sim.agents.hider_speed': expected a number"), std::string::npos) << e;
  EXPECT_NE(error_of("sim:\n  seeker:\n    occlusion: maybe\n").find("expected true or false"), std::string::npos);
  EXPECT_NE(error_of("collect:\n  episodes: 2.5\n").find("expected an integer"), std::string::npos);
  EXPECT_NE(error_of("sim: 3\n").find("expected a mapping"), std::string::npos);
}

TEST(Config, OutOfRangeNamesKey) {
  const std::string e = error_of("collect:\n  episodes: 0\n");
  EXPECT_NE(e.find("key 'collect.episodes': value 0 is out of range"), std::string::npos) << e;
  EXPECT_NE(error_of("sim:\n  obstacles:\n    placement: spiral\n").find("not one of: grid, uniform"), std::string::npos);
}

TEST(Config, MalformedYamlNamesLine) {
  const std::string e = error_of("sim:\n  agents: [1, 2\n");
  EXPECT_NE(e.find("exp.yaml: malformed YAML at line"), std::string::npos) << e;
}

TEST(Config, OverridesApplyAfterFileAndAreChecked) {
  const Config cfg = load_config(std::nullopt, {"sim.agents.hider_speed=6", "collect.settings=2v1"});
  EXPECT_EQ(cfg.sim.agents.hider_speed, 6.0);
  EXPECT_EQ(cfg.collect.settings.text(), "2v1");
  EXPECT_EQ(cfg.collect.settings.settings(), std::vector<Setting>{parse_setting("2v1")});
  try {
    load_config(std::nullopt, {"sim.agent.radius=1"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "override 'sim.agent.radius=1': unknown key 'sim.agent'");
  }
  EXPECT_THROW(load_config(std::nullopt, {"noequals"}), ConfigError);
  EXPECT_THROW(load_config(std::string("/nonexistent/x.yaml"), {}), ConfigError);
}

// A profile's `methods:` block holds for one method's runs only; an override still wins.
TEST(Config, AMethodsBlockHoldsForThatMethodOnly) {
  const std::string profile = ::testing::TempDir() + "/methods_profile.yaml";
  std::ofstream(profile) << "train:\n  human_share: 0.3\n"
                            "methods:\n  pe-t:\n    train:\n      team_frame: own\n      human_share: 0.1\n";
  const std::string later = ::testing::TempDir() + "/methods_later.yaml";
  std::ofstream(later) << "train:\n  human_share: 0.4\n";
  const Config pet = load_configs(Config{}, {profile, later}, {"train.method=pe-t"}, MethodBlocks::Apply);
  EXPECT_EQ(pet.train.team_frame, TeamFrame::Own);
  EXPECT_EQ(pet.train.human_share, 0.1);  // over a later file's plain key too
  const Config other = load_configs(Config{}, {profile, later}, {"train.method=pe-n"}, MethodBlocks::Apply);
  EXPECT_EQ(other.train.team_frame, TeamFrame::Reference);
  EXPECT_EQ(other.train.human_share, 0.4);
  const Config told = load_configs(Config{}, {profile}, {"train.method=pe-t", "train.human_share=0.5"}, MethodBlocks::Apply);
  EXPECT_EQ(told.train.human_share, 0.5);
  EXPECT_EQ(told.train.team_frame, TeamFrame::Own);
  EXPECT_EQ(to_yaml(told).find("methods"), std::string::npos);  // a run's config says what it ran with
  // Collecting or playing is no method's run: the block is checked, not applied.
  const Config played = load_configs(Config{}, {profile}, {"train.method=pe-t"});
  EXPECT_EQ(played.train.team_frame, TeamFrame::Reference);
  EXPECT_EQ(played.train.human_share, 0.3);
}

TEST(Config, AMethodsBlockNamesItsMistakes) {
  const auto error_of_file = [](const std::string& text) {
    const std::string path = ::testing::TempDir() + "/methods_bad.yaml";
    std::ofstream(path) << text;
    try {
      load_configs(Config{}, {path}, {});
    } catch (const ConfigError& e) {
      return std::string(e.what()).substr(path.size());
    }
    return std::string();
  };
  EXPECT_EQ(error_of_file("methods:\n  pe-x:\n    train:\n      epochs: 2\n"),
            ": key 'methods.pe-x': not a method (il, il-long, il-ft, il-long-ft, pe-n, pe-h, pe-t)");
  EXPECT_EQ(error_of_file("methods:\n  pe-t:\n    train:\n      epoch: 2\n"),
            " (methods.pe-t): unknown key 'train.epoch'");
  EXPECT_EQ(error_of_file("methods:\n  pe-t:\n    train:\n      method: il\n"),
            ": key 'methods.pe-t.train.method': a method's block cannot change the method");
  EXPECT_EQ(error_of_file("methods: 3\n"), ": key 'methods': expected a mapping of method names");
  EXPECT_EQ(error_of_file("methods:\n  pe-t: [1]\n"), ": key 'methods.pe-t': expected a mapping of config sections");
  EXPECT_EQ(error_of_file("methods:\n  pe-t:\n    tra- in:\n      epochs: 2\n"),  // a fuzzer's finding
            " (methods.pe-t): unknown key 'tra- in'");
}

TEST(Config, CrossFieldChecks) {
  EXPECT_THROW(load_config(std::nullopt, {"sim.spawn.ring_inner=19"}), ConfigError);
  EXPECT_THROW(load_config(std::nullopt, {"sim.obstacles.quadrant_min=12"}), ConfigError);
}

}  // namespace
}  // namespace hns

namespace hns {
namespace {

// A file written before a key existed resumes when the key is at its default, and
// not when it is not; a differing old key is still named.
TEST(ConfigCompare, KeysAddedSinceTheFileTakeTheirDefaults) {
  std::string old_yaml = to_yaml(Config{});
  const auto line = old_yaml.find("    pose_agents:");
  ASSERT_NE(line, std::string::npos);
  old_yaml.erase(line, old_yaml.find('\n', line) - line + 1);
  EXPECT_FALSE(first_config_difference(old_yaml, to_yaml(Config{}), {}).has_value());
  Config changed;
  changed.sim.noise.pose_agents = PoseAgents::Hiders;
  const auto differs = first_config_difference(old_yaml, to_yaml(changed), {});
  ASSERT_TRUE(differs.has_value());
  EXPECT_NE(differs->find("sim.noise.pose_agents"), std::string::npos) << *differs;
  Config seed;
  seed.collect.seed = 4;
  EXPECT_NE(first_config_difference(old_yaml, to_yaml(seed), {}).value_or("").find("collect.seed"), std::string::npos);
}

// A dataset collected by heuristic seekers may be resumed with another evaluation
// precision or training section (neither shapes its episodes); one a learned policy
// drove may not change its precision, and a training run may change eval.* only.
TEST(ConfigCompare, ResumeIgnoresOnlyTheSectionsThatDoNotShapeTheOutput) {
  Config heuristic;
  Config precision = heuristic;
  precision.eval.precision = ActPrecision::Bf16;
  precision.train.epochs = heuristic.train.epochs + 3;
  const std::string stored = to_yaml(heuristic);
  EXPECT_FALSE(first_config_difference(stored, to_yaml(precision), dataset_resume_free_keys(stored)).has_value());
  Config seed = heuristic;
  seed.collect.seed = 9;
  EXPECT_TRUE(first_config_difference(stored, to_yaml(seed), dataset_resume_free_keys(stored)).has_value());

  Config learned = heuristic;
  learned.collect.policy = "runs/il-long";
  Config learned_bf16 = learned;
  learned_bf16.eval.precision = ActPrecision::Bf16;
  const std::string learned_stored = to_yaml(learned);
  const auto differs = first_config_difference(learned_stored, to_yaml(learned_bf16), dataset_resume_free_keys(learned_stored));
  ASSERT_TRUE(differs.has_value());
  EXPECT_NE(differs->find("eval.precision"), std::string::npos) << *differs;

  EXPECT_NE(first_config_difference(stored, to_yaml(precision), run_resume_free_keys()).value_or("").find("train.epochs"),
            std::string::npos);
  Config only_eval = heuristic;
  only_eval.eval.precision = ActPrecision::Bf16;
  EXPECT_FALSE(first_config_difference(stored, to_yaml(only_eval), run_resume_free_keys()).has_value());
  EXPECT_TRUE(first_config_difference(stored, to_yaml(only_eval), resume_free_keys()).has_value());
}

}  // namespace
}  // namespace hns
