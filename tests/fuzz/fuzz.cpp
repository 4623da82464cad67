// A seeded random-mutation fuzzer for the three parsers that read user files: the
// YAML config loader, the dataset reader and the checkpoint header/reader.
//   hns_fuzz TARGET SECONDS [--seed N] [--out DIR]   mutate and run for SECONDS
//   hns_fuzz TARGET --replay DIR                     rerun saved inputs (regressions)
// TARGET: config, dataset or checkpoint. Each input runs in a forked child: a crash,
// a hang (10 s) or an exception other than the parser's own error type is saved to
// DIR and counted, and makes the exit status 1.
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

#include "../../src/learn/checkpoint.hpp"
#include "hns/config/config.hpp"
#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"
#include "hns/learn/model.hpp"
#include "hns/learn/train.hpp"
#include "hns/sim/rng.hpp"
#include "hns/util/files.hpp"

namespace fs = std::filesystem;
using namespace hns;

namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// One random edit: flip bits, set a byte to an edge value, insert, delete, repeat a
// slice, or splice in a token that parsers treat specially.
std::string mutate(std::string s, Rng& rng) {
  static const std::vector<std::string> tokens{"\n", ":", "- ", "{", "}", "[", "]", "\"", "'", "&a", "*a", "!!",
                                               "nan", "-1", "1e308", "999999999999", "\xff", std::string(1, '\0'),
                                               "null", "~", "<<: ", "\t"};
  const int edits = 1 + rng.below(4);
  for (int e = 0; e < edits; ++e) {
    const size_t at = s.empty() ? 0 : static_cast<size_t>(rng.below(static_cast<int>(s.size())));
    switch (rng.below(6)) {
      case 0:
        if (!s.empty()) s[at] = static_cast<char>(s[at] ^ (1 << rng.below(8)));
        break;
      case 1:
        if (!s.empty()) s[at] = "\x00\x01\x7f\x80\xff"[rng.below(5)];
        break;
      case 2:
        s.insert(at, tokens[static_cast<size_t>(rng.below(static_cast<int>(tokens.size())))]);
        break;
      case 3:
        if (!s.empty()) s.erase(at, 1 + static_cast<size_t>(rng.below(16)));
        break;
      case 4: {
        const size_t len = std::min<size_t>(s.size() - std::min(at, s.size()), 1 + rng.below(32));
        s.insert(at, s.substr(at, len));
        break;
      }
      default:
        if (!s.empty()) s.resize(at);  // truncation
    }
  }
  return s;
}

struct Target {
  std::vector<std::string> seeds;            // valid inputs to start from
  std::function<void(const std::string&)> run;  // throws only the parser's own error when it works
};

Target config_target(const std::string& scratch) {
  Target t;
  for (const char* name : {"configs/default.yaml", "configs/profiles/cpu.yaml", "configs/profiles/smoke.yaml"})
    t.seeds.push_back(read_bytes(std::string(HNS_SOURCE_DIR) + "/" + name));
  const std::string path = scratch + "/config.yaml";
  t.run = [path](const std::string& input) {
    write_bytes(path, input);
    try {
      load_config(path, {});
    } catch (const ConfigError&) {
    }
    // The same text as one override value.
    try {
      load_config(std::nullopt, {"sim.time.episode_seconds=" + input.substr(0, 64)});
    } catch (const ConfigError&) {
    }
  };
  return t;
}

Target dataset_target(const std::string& scratch) {
  Target t;
  Config cfg;
  cfg.collect.settings = "2v1";
  cfg.collect.episodes = 1;
  cfg.sim.time.episode_seconds = 3;
  const std::string seed = scratch + "/seed.h5";
  collect(cfg, seed, false);
  t.seeds.push_back(read_bytes(seed));
  const std::string path = scratch + "/dataset.h5";
  t.run = [path](const std::string& input) {
    write_bytes(path, input);
    try {
      DatasetReader reader(path);
      for (const auto& name : reader.episodes()) reader.read(name);
    } catch (const DatasetError&) {
    }
  };
  return t;
}

Target checkpoint_target(const std::string& scratch) {
  Target t;
  CheckpointMeta meta;
  meta.kind = NetKind::Single;
  meta.outputs = 2;
  meta.frames = 5;
  meta.size = 32;
  meta.channels = 20;
  // Seeds: the header JSON alone ("J" + text), and a whole checkpoint file ("F" + bytes).
  t.seeds.push_back("J" + meta.to_json().dump());
  PolicyNet net(NetKind::Single, 20, 2);
  const std::string file = scratch + "/seed.pt";
  save_checkpoint(file, net, meta);
  t.seeds.push_back("F" + read_bytes(file));
  const std::string path = scratch + "/checkpoint.pt";
  t.run = [path](const std::string& input) {
    if (input.empty()) return;
    try {
      if (input[0] == 'J') {
        try {
          CheckpointMeta::from_json(nlohmann::json::parse(input.substr(1)));
        } catch (const nlohmann::json::exception&) {
        }
      } else {
        write_bytes(path, input.substr(1));
        load_checkpoint(path);
      }
    } catch (const TrainError&) {
    }
  };
  return t;
}

int usage() {
  std::cerr << "usage: hns_fuzz config|dataset|checkpoint SECONDS [--seed N] [--out DIR] | TARGET --replay DIR\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  const std::string name = argv[1];
  std::string out = "fuzz-findings", replay;
  double seconds = 0;
  uint64_t seed = 1;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--replay" && i + 1 < argc) replay = argv[++i];
    else if (a == "--seed" && i + 1 < argc) seed = std::stoull(argv[++i]);
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else seconds = std::atof(a.c_str());
  }
  const std::string scratch = (fs::temp_directory_path() / ("hns_fuzz_" + name + "_" + std::to_string(::getpid()))).string();
  fs::create_directories(scratch);
  fs::create_directories(out);
  Target target;
  if (name == "config") target = config_target(scratch);
  else if (name == "dataset") target = dataset_target(scratch);
  else if (name == "checkpoint") target = checkpoint_target(scratch);
  else return usage();
  torch::set_num_threads(1);  // no thread pool to inherit across fork()

  // Every input runs in a forked child, so a crash or a hang is recorded and the run
  // goes on. In the child, the dataset reader's own watchdog (3 s) turns an HDF5 hang
  // into its one-line error (exit 2); SIGALRM after 10 s catches any other hang.
  ::setenv("HNS_READ_TIMEOUT_S", "3", 1);
  long runs = 0, findings = 0, crashes = 0, hangs = 0, watchdog = 0;
  auto save = [&](const std::string& kind, const std::string& input) {
    const std::string path = out + "/" + kind + "-" + name + "-" + std::to_string(runs);
    write_bytes(path, input);
    std::cerr << "hns_fuzz: " << kind << " -> " << path << "\n";
  };
  auto run_one = [&](const std::string& input) {
    std::fflush(nullptr);
    const pid_t child = ::fork();
    if (child == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      ::alarm(10);
      try {
        target.run(input);
      } catch (const std::exception& e) {
        std::cerr << "hns_fuzz: unexpected exception: " << e.what() << "\n";
        std::_Exit(3);
      }
      std::_Exit(0);
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    if (WIFSIGNALED(status)) {
      const bool hang = WTERMSIG(status) == SIGALRM;
      ++(hang ? hangs : crashes);
      save(hang ? "hang" : "crash", input);
    } else if (WEXITSTATUS(status) == 3) {
      ++findings;
      save("finding", input);
    } else if (WEXITSTATUS(status) == 2) {
      ++watchdog;  // the reader's watchdog stopped an HDF5 hang with its one line
    }
    ++runs;
  };
  const auto summary = [&] {
    std::cout << " crashes=" << crashes << " hangs=" << hangs << " findings=" << findings
              << " stopped_by_read_watchdog=" << watchdog << "\n";
    return crashes + hangs + findings ? 1 : 0;
  };

  if (!replay.empty()) {
    for (const auto& e : fs::directory_iterator(replay)) run_one(read_bytes(e.path().string()));
    std::cout << "fuzz " << name << ": replayed " << runs << " inputs,";
    fs::remove_all(scratch);
    return summary();
  }
  Rng rng(seed);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (const auto& s : target.seeds) run_one(s);
  while (std::chrono::steady_clock::now() < end) {
    const std::string& base = target.seeds[static_cast<size_t>(rng.below(static_cast<int>(target.seeds.size())))];
    std::string input = mutate(base, rng);
    if (name == "checkpoint" && !input.empty() && input[0] != 'J' && input[0] != 'F') input[0] = base[0];
    run_one(input);
  }
  std::cout << "fuzz " << name << ": executions=" << runs << " seconds=" << seconds << " seed=" << seed;
  fs::remove_all(scratch);
  return summary();
}
