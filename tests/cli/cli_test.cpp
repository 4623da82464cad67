// Bad input: one line naming what is wrong, a non-zero exit, nothing left behind.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../scratch.hpp"
#include "hns/data/dataset.hpp"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int status = 0;
  std::string err;
};

// Runs hns with the arguments (after an optional env prefix); captures stderr.
CliRun hns_env(const std::string& prefix, const std::string& args) {
  const std::string err_file = (hns::test_scratch_folder("hns_cli_err_") / "stderr").string();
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
  return hns::test_scratch_folder("hns_cli_");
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

// A flag bound to a config key hands the config parser the user's text: a bad value is one
// line naming the flag, the text and the key, and status 2.
TEST(Cli, BadFlagValuesNameTheFlagAndTheKey) {
  const fs::path out = scratch() / "f.h5";
  const auto expect_line = [](const std::string& args, const std::string& line) {
    const CliRun r = hns(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.err, "hns: error: " + line + "\n") << args;
  };
  expect_line("eval --episodes abc", "--episodes abc: key 'eval.episodes': expected a number, got 'abc'");
  expect_line("eval --episodes -3", "--episodes -3: key 'eval.episodes': value -3 is out of range [1, 100000000]");
  expect_line("eval --episodes 2.5", "--episodes 2.5: key 'eval.episodes': expected an integer, got '2.5'");
  expect_line("eval --precision fp64",
              "--precision fp64: key 'eval.precision': 'fp64' is not one of: fp32, bf16, int8");
  expect_line("collect --jobs -1 --out " + out.string(),
              "--jobs -1: key 'run.jobs': value -1 is out of range [0, 1024]");
  expect_line("guide --time-scale fast --out " + out.string(),
              "--time-scale fast: key 'guide.time_scale': expected a number, got 'fast'");
  expect_line("bench render --size 8", "--size 8: key 'observation.size': value 8 is out of range [32, 2048]");
  // Two flags of one key, and a trailing override's own problem named as the parser names it.
  expect_line("collect --setting 3v3 --settings all --out " + out.string(), "give --setting or --settings, not both");
  expect_line("eval --episodes 2 eval.episodes=abc",
              "override 'eval.episodes=abc': key 'eval.episodes': expected a number, got 'abc'");
  EXPECT_FALSE(fs::exists(out));
}

// Flags apply after the --config files and before the trailing overrides.
TEST(Cli, FlagsComeAfterTheConfigAndBeforeTrailingOverrides) {
  const fs::path config = scratch() / "jobs.yaml";
  std::ofstream(config) << "run:\n  jobs: 2\n";
  const auto resolved_jobs = [](const std::string& args) {
    const std::string cmd = std::string(HNS_BINARY) + " config " + args + " 2>/dev/null";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    std::string text;
    for (std::array<char, 4096> buffer; pipe && std::fgets(buffer.data(), buffer.size(), pipe);) text += buffer.data();
    if (pipe) ::pclose(pipe);
    const auto at = text.find("\n  jobs: ");
    return at == std::string::npos ? std::string("?") : text.substr(at + 9, text.find_first_of(" \n", at + 9) - at - 9);
  };
  EXPECT_EQ(resolved_jobs("--config " + config.string()), "2");
  EXPECT_EQ(resolved_jobs("--config " + config.string() + " --jobs 3"), "3");
  EXPECT_EQ(resolved_jobs("--jobs 3 --config " + config.string()), "3");
  EXPECT_EQ(resolved_jobs("--config " + config.string() + " --jobs 3 run.jobs=5"), "5");
}

TEST(Cli, ConfigFileProblems) {
  const fs::path dir = scratch(), out = dir / "c.h5";
  expect_one_line_error(hns("collect --config " + (dir / "nope.yaml").string() + " --out " + out.string()),
                        "no such config file");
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
  expect_one_line_error(hns("collect --setting 2v1 --episodes 1 --resume --out " + path.string() +
                            " sim.time.episode_seconds=6"),
                        "sim.time.episode_seconds: 5 in the file, 6 now");
  // Threads and the episode count may change: the dataset is extended.
  EXPECT_EQ(hns("collect --setting 2v1 --episodes 2 --jobs 1 --resume --out " + path.string() +
                " sim.time.episode_seconds=5").status,
            0);
}


// Outputs: nothing is destroyed that the command was not asked to write.
std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A small dataset, made once per test process.
fs::path small_dataset() {
  const fs::path path = scratch() / "small.h5";
  if (!fs::exists(path))
    EXPECT_EQ(hns("collect --setting 2v1 --episodes 1 --out " + path.string() + " sim.time.episode_seconds=5").status, 0);
  return path;
}

TEST(CliOutputs, AnExistingDatasetIsReplacedOnlyOnOverwrite) {
  const fs::path data = small_dataset();
  const std::string before = bytes_of(data);
  const std::string args = "collect --setting 2v1 --episodes 2 --out " + data.string() + " sim.time.episode_seconds=5";
  expect_one_line_error(hns(args), "--overwrite");
  EXPECT_EQ(bytes_of(data), before);
  // --overwrite writes beside it and renames: the new file, no partial or lock left.
  const fs::path copy = scratch() / "replaced.h5";
  fs::copy_file(data, copy, fs::copy_options::overwrite_existing);
  ASSERT_EQ(hns("collect --setting 2v1 --episodes 2 --overwrite --out " + copy.string() + " sim.time.episode_seconds=5").status, 0);
  EXPECT_NE(bytes_of(copy), before);
  EXPECT_FALSE(fs::exists(copy.string() + ".partial"));
  EXPECT_FALSE(fs::exists(copy.string() + ".lock"));
  expect_one_line_error(hns("collect --setting 2v1 --overwrite --resume --out " + copy.string()), "not both");
}

TEST(CliOutputs, AnOutputThatIsAnInputIsRefused) {
  const fs::path data = small_dataset();
  const std::string before = bytes_of(data);
  expect_one_line_error(hns("replay " + data.string() + " --video " + data.string()), "also an input");
  expect_one_line_error(hns("replay " + data.string() + " --video " + data.string() + " --overwrite"), "also an input");
  const fs::path link = scratch() / "link.h5";
  fs::remove(link);
  fs::create_symlink(data, link);
  expect_one_line_error(hns("export " + data.string() + " --out " + link.string() + " --overwrite"), "also an input");
  expect_one_line_error(hns("eval --setting 2v1 --seeds 1 --episodes 1 --out " + data.string()), "--overwrite");
  // The frames folder holding the input (hns replay d.h5 --frames .) is never emptied.
  expect_one_line_error(hns("replay " + data.string() + " --frames " + data.parent_path().string()), "input");
  EXPECT_EQ(bytes_of(data), before);
}

TEST(CliOutputs, FramesGoOnlyIntoAnEmptyOrOwnFolder) {
  const fs::path data = small_dataset();
  const fs::path foreign = scratch() / "foreign_frames";
  fs::create_directories(foreign);
  std::ofstream(foreign / "notes.txt") << "mine";
  expect_one_line_error(hns("replay " + data.string() + " --frames " + foreign.string() + " --size 64"), "not empty");
  EXPECT_EQ(bytes_of(foreign / "notes.txt"), "mine");
  // A folder of its own is written again: only its numbered frames are replaced.
  const fs::path own = scratch() / "own_frames";
  fs::remove_all(own);
  ASSERT_EQ(hns("replay " + data.string() + " --frames " + own.string() + " --size 64").status, 0);
  EXPECT_TRUE(fs::exists(own / "00000.png"));
  std::ofstream(own / "notes.txt") << "mine";
  ASSERT_EQ(hns("replay " + data.string() + " --frames " + own.string() + "/ --size 64").status, 0);
  EXPECT_EQ(bytes_of(own / "notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(own.string() + ".partial"));
}

TEST(CliOutputs, ASecondWriterIsRefused) {
  const fs::path out = scratch() / "locked.h5";
  const std::string lock = out.string() + ".lock";
  const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);  // as a first collect holds it
  expect_one_line_error(hns("collect --setting 2v1 --episodes 1 --out " + out.string()), "another hns process");
  EXPECT_FALSE(fs::exists(out));
  ::close(fd);
  fs::remove(lock);
}

TEST(CliOutputs, TrainInputsAreChecked) {
  const std::string data = small_dataset().string();
  const std::string run = (scratch() / "run_checked").string();
  // Overrides after a multi-value flag are overrides, not files.
  expect_one_line_error(hns("train --method il --data " + data + " " + data + " train.subset=7 --out " + run),
                        "train.subset");
  expect_one_line_error(hns("train --method il --data " + data + "," + data + " --out " + run), "same file");
  expect_one_line_error(hns("train --method pe-t --data " + data + " --out " + run), "--no-finetune");
  EXPECT_FALSE(fs::exists(run));
}

// A real SIGINT to a running guide session: it ends normally, the episodes so far are
// kept (at most the last one truncated, when the signal came mid-episode), and
// --resume continues after them.
TEST(CliOutputs, SigintKeepsTheGuidanceRecorded) {
  const fs::path out = scratch() / "interrupted.h5";
  fs::remove(out);
  const std::string cmd = std::string(HNS_BINARY) + " guide --operator scripted --setting 2v1 --episodes 100000 --out " +
                          out.string() +
                          // The signal is sent once the file exists and a second later: a slow start
                          // (a sanitizer build, a loaded machine) would otherwise get it before the
                          // handler is in place, while a background job still ignores SIGINT.
                          " >/dev/null 2>&1 & pid=$!; until [ -e " + out.string() +
                          " ]; do sleep 0.1; done; sleep 1; kill -INT $pid; wait $pid";
  const int raw = std::system(("bash -c '" + cmd + "'").c_str());
  EXPECT_EQ(WEXITSTATUS(raw), 0);
  size_t before = 0;
  {
    hns::DatasetReader reader(out.string());
    before = reader.episodes().size();
    ASSERT_GT(before, 0u);
    for (size_t i = 0; i + 1 < before; ++i) EXPECT_FALSE(reader.read(i).truncated) << i;
  }
  ASSERT_EQ(hns("guide --operator scripted --setting 2v1 --episodes " + std::to_string(before + 1) + " --resume --out " +
                out.string())
                .status,
            0);
  hns::DatasetReader reader(out.string());
  EXPECT_EQ(reader.episodes().size(), before + 1);
  EXPECT_FALSE(reader.read(before).truncated);
}

// Found by scripts/fuzz: a damaged global heap crashes HDF5 1.10 itself; hns reports
// the file as corrupt in one line.
TEST(CliOutputs, AFileThatCrashesHdf5IsACorruptFile) {
  const std::string crasher = std::string(HNS_SOURCE_DIR) + "/tests/fuzz/regressions/dataset/global_heap_crash.h5";
  const std::string before = bytes_of(crasher);
  expect_one_line_error(hns("replay " + crasher + " --video " + (scratch() / "crash.mp4").string()), "corrupt");
  expect_one_line_error(hns("train --method il --data " + crasher + " --out " + (scratch() / "crash_run").string()),
                        "corrupt");
  EXPECT_EQ(bytes_of(crasher), before);
}

TEST(CliOutputs, ConfigsThatAreNotFilesAndEmptyOutputs) {
  const fs::path out = scratch() / "c.h5";
  expect_one_line_error(hns("collect --config " + scratch().string() + " --out " + out.string()), "is a folder");
  expect_one_line_error(hns("collect --config /dev/zero --out " + out.string()), "not a regular file");
  expect_one_line_error(hns("collect --setting 2v1 --episodes 1 --out ''"), "empty");
  expect_one_line_error(hns("replay " + small_dataset().string() + " --video " + (scratch() / "v.mp4").string() +
                            " --size 100000"),
                        "at most 8192");
  EXPECT_FALSE(fs::exists(out));
}
}  // namespace

namespace {
// --operator on eval: the two headless operators guide, anything else is one line.
TEST(Cli, EvalOperatorTakesTheHeadlessOnes) {
  expect_one_line_error(hns("eval --setting 2v1 --seeds 1 --episodes 1 --operator human"), "scripted or planner");
  const fs::path out = scratch() / "planner.json";
  const CliRun r = hns("eval --setting 2v1 --seeds 1 --episodes 2 --operator planner --out " + out.string() +
                       " sim.time.episode_seconds=20");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out);
  std::stringstream json;
  json << in.rdbuf();
  EXPECT_NE(json.str().find("\"human_share\""), std::string::npos) << json.str().substr(0, 300);
  EXPECT_NE(json.str().find("operator: planner"), std::string::npos);  // the resolved config names it
}

TEST(Cli, GuideWithoutADisplaySuggestsXvfb) {
  const fs::path out = scratch() / "g.h5";
  const CliRun r = hns_env("env -u DISPLAY -u WAYLAND_DISPLAY", "guide --setting 2v1 --episodes 1 --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--operator planner"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
}  // namespace

namespace {
// A served session is a person's under any profile: the cpu profile's planner operator gives way,
// and the start line says so (issue 66), where it was an error asking for guide.operator=human.
TEST(Cli, ServeTakesThePersonsOperatorUnderAnyProfile) {
  const fs::path out = scratch() / "served";
  const fs::path log = scratch() / "serve.log";
  const std::string cmd = "timeout --preserve-status -s INT 4 " + std::string(HNS_BINARY) + " guide --serve 127.0.0.1:0 --config " +
                          std::string(HNS_SOURCE_DIR) + "/configs/profiles/cpu.yaml --out " + out.string() + " > " +
                          log.string() + " 2>&1";
  const int raw = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_EQ(WEXITSTATUS(raw), 0) << text;
  EXPECT_NE(text.find("guide.operator planner -> human"), std::string::npos) << text;
  EXPECT_NE(text.find("http://127.0.0.1:"), std::string::npos) << text;
  EXPECT_EQ(text.find("must be human"), std::string::npos) << text;
}
}  // namespace
