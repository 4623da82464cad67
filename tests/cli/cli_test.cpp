// Bad input: one line naming what is wrong, a non-zero exit, nothing left behind.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int status = 0;
  std::string err;
};

// Runs hns with the arguments (after an optional env prefix); captures stderr.
CliRun hns_env(const std::string& prefix, const std::string& args) {
  const std::string err_file = (fs::temp_directory_path() / ("hns_cli_err_" + std::to_string(::getpid()))).string();
  const std::string cmd = prefix + " " + std::string(HNS_BINARY) + " " + args + " >/dev/null 2>" + err_file;
  const int raw = std::system(cmd.c_str());
  CliRun r;
  r.status = WEXITSTATUS(raw);
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}
CliRun hns(const std::string& args) { return hns_env("", args); }

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("hns_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

void expect_one_line_error(const CliRun& r, const std::string& fragment) {
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

TEST(Cli, UnknownSettings) {
  const fs::path out = scratch() / "s.h5";
  expect_one_line_error(hns("collect --setting 3vx --episodes 1 --out " + out.string()), "3vx");
  expect_one_line_error(hns("collect --setting 0v2 --episodes 1 --out " + out.string()), "0v2");
  expect_one_line_error(hns("eval --setting 0v2 --episodes 1"), "0v2");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, BadEpisodeCounts) {
  const fs::path out = scratch() / "e.h5";
  expect_one_line_error(hns("collect --setting 2v1 --episodes 0 --out " + out.string()), "collect.episodes");
  expect_one_line_error(hns("collect --setting 2v1 --episodes -3 --out " + out.string()), "collect.episodes");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, ConfigFileProblems) {
  const fs::path dir = scratch(), out = dir / "c.h5";
  expect_one_line_error(hns("collect --config " + (dir / "nope.yaml").string() + " --out " + out.string()),
                        "cannot open config file");
  std::ofstream(dir / "bad.yaml") << "sim: [1, 2\n";
  expect_one_line_error(hns("collect --config " + (dir / "bad.yaml").string() + " --out " + out.string()),
                        "malformed YAML");
  std::ofstream(dir / "typo.yaml") << "sim:\n  agents:\n    hider_sped: 3\n";
  expect_one_line_error(hns("collect --config " + (dir / "typo.yaml").string() + " --out " + out.string()),
                        "unknown key 'sim.agents.hider_sped'");
  expect_one_line_error(hns("collect --out " + out.string() + " sim.agents.radius=big"), "sim.agents.radius");
  expect_one_line_error(hns("collect --out " + out.string() + " --frobnicate"), "frobnicate");
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, UnwritableOutput) {
  expect_one_line_error(hns("collect --setting 2v1 --episodes 1 --out /proc/hns/x.h5"), "/proc/hns");
}

TEST(Cli, ResumeOnAForeignFileLeavesItUntouched) {
  const fs::path path = scratch() / "foreign.h5";
  std::ofstream(path) << "hello";
  expect_one_line_error(hns("collect --setting 2v1 --episodes 1 --resume --out " + path.string()), "not an HDF5");
  std::ifstream in(path);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "hello");
}

TEST(Cli, ResumeWithAnotherConfigIsRefused) {
  const fs::path path = scratch() / "mine.h5";
  ASSERT_EQ(hns("collect --setting 2v1 --episodes 1 --out " + path.string() + " sim.time.episode_seconds=5").status, 0);
  expect_one_line_error(hns("collect --setting 2v1 --episodes 2 --resume --out " + path.string() +
                            " sim.time.episode_seconds=5"),
                        "another config");
}

}  // namespace

namespace {
TEST(Cli, GuideWithoutADisplaySuggestsXvfb) {
  const fs::path out = scratch() / "g.h5";
  const CliRun r = hns_env("env -u DISPLAY -u WAYLAND_DISPLAY", "guide --setting 2v1 --episodes 1 --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--operator scripted"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
}  // namespace
