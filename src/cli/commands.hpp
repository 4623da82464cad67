#pragma once
// The subcommands of `hns`. Each returns the process exit status.
#include <list>
#include <optional>
#include <string>
#include <vector>

namespace hns::cli {

// A flag bound to a config key (bind_key in support.hpp): given, its text is the override KEY=TEXT.
struct KeyFlag {
  std::string flag, key;
  std::optional<std::string> text;  // the user's own, or the command's fallback
};

// Options every command shares: --config FILE, the flags bound to config keys (--jobs
// and the command's) and trailing key.path=value overrides.
struct CommonOptions {
  std::vector<std::string> configs;  // --config, repeatable: composed in order
  std::vector<std::string> overrides;
  std::list<KeyFlag> key_flags;  // in the order bound; a list, as CLI11 holds each text's address
  bool overwrite = false;        // an existing output may be replaced (commands that write one)
};

struct CollectOptions {
  CommonOptions common;
  std::optional<std::string> shard;
  std::string out;
  bool resume = false;
};

struct GuideOptions {
  CommonOptions common;
  std::optional<std::string> policy, serve, replay;
  long practice = 0;
  double minutes = 0;
  long max_participants = 32;
  std::optional<std::string> participants;  // --serve: the study's ids, comma-separated
  std::string out;
  bool resume = false;
};

struct EvalOptions {
  CommonOptions common;
  std::optional<std::string> oracle, shard, save_rollouts, out;
};

struct BenchSimOptions {
  CommonOptions common;
  std::string setting = "3v3";
  long episodes = 20;
  long seed = 0;
};

struct ReplayCliOptions {
  CommonOptions common;
  std::string data;
  long episode = 0;
  std::string view = "god";
  std::optional<std::string> video, frames;
  long size = 512;
  long fps = 5;  // one frame per decision step: real time
};

struct ExportOptions {
  CommonOptions common;
  std::string data, out;
  std::string format = "hns";
  std::optional<long> size;  // hns: 156, robomimic: observation.size
  std::string target = "long";
  std::string actions = "normalized";  // robomimic: normalized ([-1, 1]) or metres
};

struct BenchRenderOptions {
  CommonOptions common;
  std::string setting = "3v3";
  long episodes = 3;
};

struct TrainOptions {
  CommonOptions common;
  std::optional<std::string> profile;
  std::vector<std::string> data, human;
  std::optional<std::string> from;
  std::string out;
  bool resume = false;
  bool no_finetune = false;
  // Distributed training (else from torchrun's WORLD_SIZE, RANK, MASTER_ADDR, MASTER_PORT).
  std::optional<long> world_size, rank;
  std::optional<std::string> master;  // HOST:PORT
  double dist_timeout = 120;
};

struct BenchTrainOptions {
  CommonOptions common;
  std::optional<std::string> data;
  std::vector<long> sizes{32, 48, 64};
  long steps = 5;
  long episodes = 4;
  std::string samples = "memory";
  std::string precisions = "fp32,bf16";  // a comma list: each size in each, in turn
};

struct BenchServeOptions {
  CommonOptions common;
  std::vector<long> sessions{1, 8};
  double seconds = 10;
  std::string setting = "3v3";
};

struct BenchInferOptions {
  CommonOptions common;
  std::string policy, data;
  long batch = 128;
  long episodes = 4;
};

struct GradcamOptions {
  CommonOptions common;
  std::string policy, data, out;
  long episode = 0, seeker = 0, every = 25;
};

struct AnalyzeTargetsOptions {
  CommonOptions common;
  std::string policy, data;
  bool all_episodes = false;
};

struct AnalyzeGuidanceOptions {
  CommonOptions common;
  std::string before, after, course;
  std::vector<std::string> data, fit;
};

struct AnalyzeTeamOptions {
  CommonOptions common;
  std::string network;  // a run folder or a team checkpoint
  std::vector<std::string> data;
  std::optional<std::string> out;  // the CSV
};

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
  bool overwrite = false;
};

int run_merge(const MergeOptions& o);

struct QuantizeOptions {
  CommonOptions common;
  std::string run;
};
int run_quantize(const QuantizeOptions& o);

struct InfoOptions {
  std::string path;
};
int run_info(const InfoOptions& o);
int run_gradcam(const GradcamOptions& o);
int run_analyze_targets(const AnalyzeTargetsOptions& o);
int run_analyze_guidance(const AnalyzeGuidanceOptions& o);
int run_analyze_team(const AnalyzeTeamOptions& o);
int run_collect(const CollectOptions& o);
int run_guide(const GuideOptions& o);
int run_train(const TrainOptions& o);
int run_bench_train(const BenchTrainOptions& o);
int run_bench_infer(const BenchInferOptions& o);
int run_bench_serve(const BenchServeOptions& o);
int run_replay(const ReplayCliOptions& o);
int run_export(const ExportOptions& o);
int run_bench_render(const BenchRenderOptions& o);

struct BenchEnvOptions {
  CommonOptions common;
  std::string setting = "3v3";
  std::vector<long> envs = {1, 16};
  long steps = 200;
  long threads = 0;
};
int run_bench_env(const BenchEnvOptions& o);
int run_eval(const EvalOptions& o);
int run_bench_sim(const BenchSimOptions& o);
int run_config(const CommonOptions& o);

}  // namespace hns::cli
