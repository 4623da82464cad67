#include "commands.hpp"

#include <cstdlib>
#include <filesystem>
#include <map>
#include <new>
#include <sstream>
#include <fstream>
#include <iostream>
#include <thread>

#include "hns/config/config.hpp"
#include "hns/data/dataset.hpp"
#include "hns/eval/bench.hpp"
#include "hns/env/env.hpp"
#include "hns/eval/collect.hpp"
#include "hns/eval/evaluate.hpp"
#include "hns/eval/merge.hpp"
#include "hns/eval/runner.hpp"
#include "hns/eval/teachers.hpp"
#include "hns/util/files.hpp"
#include "hns/util/text.hpp"
#include "hns/util/parallel.hpp"
#include "hns/render/gl_context.hpp"
#include "hns/replay/views.hpp"
#include "hns/guide/record.hpp"
#include "hns/guide/operator.hpp"
#include "outputs.hpp"
#ifdef HNS_WITH_TORCH
#include "hns/learn/bench.hpp"
#include "hns/learn/analyze.hpp"
#include "hns/learn/export.hpp"
#include "hns/learn/gradcam.hpp"
#include "hns/learn/policy.hpp"
#include "hns/learn/train.hpp"
#endif

namespace fs = std::filesystem;

namespace hns::cli {

namespace {

constexpr int kBadInput = 2;

int fail(const std::string& message, int status = kBadInput) {
  std::cerr << "hns: error: " << message << "\n";
  return status;
}

// How --policy's runs are loaded: through LibTorch, or not at all in a build without it.
PolicyLoader policy_loader(const Config& cfg) {
#ifdef HNS_WITH_TORCH
  return learned_policy_loader(cfg);
#else
  (void)cfg;
  return [](const std::string& run) -> std::shared_ptr<SeekerPolicy> {
    throw std::invalid_argument(run + ": learned policies need a build with LibTorch (HNS_WITH_TORCH=ON)");
  };
#endif
}

// A command's own --setting (the benches'; others set a config key), parsed once here.
Setting setting_option(const std::string& text) {
  try {
    return parse_setting(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--setting: ") + e.what());
  }
}

// Flags are overrides of config keys, applied after the file and before trailing ones.
Config resolve(const CommonOptions& common, std::vector<std::string> flag_overrides) {
  if (common.jobs >= 0) flag_overrides.push_back("run.jobs=" + std::to_string(common.jobs));
  flag_overrides.insert(flag_overrides.end(), common.overrides.begin(), common.overrides.end());
  return load_configs(Config{}, common.configs, flag_overrides);
}

// Fails before any work if the output's folder cannot be made or written.
void check_writable(const std::string& out) {
  const fs::path parent = fs::absolute(out).parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent)) throw DatasetError(out + ": cannot create folder " + parent.string());
  // A probe file says whether the folder takes files, and why not (read-only, full).
  const fs::path probe = parent / (".hns-write-test-" + std::to_string(::getpid()));
  try {
    write_file_atomically(probe.string(), "");
  } catch (const WriteError& e) {
    throw DatasetError(write_failure(out, "folder " + parent.string() + " takes no new file", e.error));
  }
  fs::remove(probe, ec);
  if (fs::is_directory(out)) throw DatasetError(out + ": is a folder, expected a file path");
}

// The first line of an error message (library messages can carry a trace).
std::string first_line(const char* what) {
  const std::string text(what);
  return text.substr(0, text.find('\n'));
}

// Runs a command body: every error becomes one line; bad input exits 2, a bug 1.
template <class Body>
int guarded(Body&& body) {
  try {
    return body();
  } catch (const OutputError& e) {
    return fail(e.what());
  } catch (const ConfigError& e) {
    return fail(e.what());
  } catch (const DatasetError& e) {
    return fail(e.what());
  } catch (const RenderError& e) {
    return fail(e.what());
  } catch (const MergeError& e) {
    return fail(e.what());
  } catch (const WriteError& e) {
    return fail(e.what());
#ifdef HNS_WITH_TORCH
  } catch (const TrainError& e) {
    return fail(e.what());
#endif
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    return fail(first_line(e.what()));
  } catch (const std::bad_alloc&) {
    return fail("out of memory (a size or count too large for this machine?)");
  } catch (const std::exception& e) {
    return fail("internal error: " + first_line(e.what()), 1);
  } catch (...) {
    return fail("internal error: an unknown exception (HDF5 or a library below it)", 1);
  }
}

// The files a command reads besides its data: the config file and every run folder
// named by a policy spec ("run", "name=run,...").
std::vector<std::string> spec_inputs(const CommonOptions& common, const std::string& policy_spec = "") {
  std::vector<std::string> inputs;
  inputs.insert(inputs.end(), common.configs.begin(), common.configs.end());
  for (const auto& part : split_list(policy_spec)) {
    const std::string run = part.substr(part.find('=') == std::string::npos ? 0 : part.find('=') + 1);
    if (run.empty() || run == "heuristic") continue;
    inputs.push_back(run);
    inputs.push_back(run + "/policy.pt");
  }
  return inputs;
}


}  // namespace

int run_collect(const CollectOptions& o) {
  return guarded([&]() -> int {
    std::vector<std::string> flags;
    if (o.setting && o.settings) return fail("give --setting or --settings, not both");
    if (o.setting) flags.push_back("collect.settings=" + *o.setting);
    if (o.settings) flags.push_back("collect.settings=" + *o.settings);
    if (o.episodes) flags.push_back("collect.episodes=" + std::to_string(*o.episodes));
    if (o.seed) flags.push_back("collect.seed=" + std::to_string(*o.seed));
    if (o.policy) flags.push_back("collect.policy=" + *o.policy);
    if (o.label) flags.push_back("collect.label=" + *o.label);
    if (o.team) flags.push_back("collect.team=" + *o.team);
    const Config cfg = resolve(o.common, flags);
    Shard shard;
    try {
      if (o.shard) shard = parse_shard(*o.shard);
    } catch (const std::invalid_argument& e) {
      return fail(e.what());
    }
    check_file_output(o.out, spec_inputs(o.common, cfg.collect.policy), o.common.overwrite, o.resume);
    check_writable(o.out);
    OutputLock lock(o.out);
    DatasetTarget target(o.out, o.common.overwrite, o.resume);
    // A learned team is loaded per setting (its seekers' count), by the runner's caller.
    TeamForSetting team_of;
    if (cfg.collect.policy != "heuristic") {
      if (!shard.whole()) return fail("--shard: collect a learned team in one process (its lockstep batches shape its moves)");
#ifndef HNS_WITH_TORCH
      return fail("collect.policy: learned seekers need a build with LibTorch (HNS_WITH_TORCH=ON)");
#endif
      team_of = [&cfg](const Setting& setting) {
        return parse_team(cfg.collect.policy, cfg.collect.team, setting, policy_loader(cfg));
      };
    }
    const CollectSummary s = collect(cfg, target.path(), target.resume(), shard, team_of);
    target.commit();
    write_file_atomically(o.out + ".config.yaml", to_yaml(cfg));
    std::cout << "collect: wrote " << s.written << " episodes (" << s.skipped << " kept from before), "
              << s.successes << " successful, to " << o.out << "\n";
    return 0;
  });
}

int run_guide(const GuideOptions& o) {
  return guarded([&]() -> int {
    std::vector<std::string> flags;
    if (o.setting) flags.push_back("guide.setting=" + *o.setting);
    if (o.episodes) flags.push_back("guide.episodes=" + std::to_string(*o.episodes));
    if (o.seed) flags.push_back("guide.seed=" + std::to_string(*o.seed));
    if (o.op) flags.push_back("guide.operator=" + *o.op);
    if (o.time_scale) flags.push_back("guide.time_scale=" + std::to_string(*o.time_scale));
    const Config cfg = resolve(o.common, flags);
    if (cfg.guide.operator_kind == "human") {
      const std::string problem = display_problem();
      if (!problem.empty()) return fail(problem);
    }
    DeciderFactory teammates;
    if (o.policy && *o.policy != "heuristic") {
#ifdef HNS_WITH_TORCH
      teammates = policy_teammates(cfg, parse_team(*o.policy, "", cfg.guide.setting, policy_loader(cfg)));
#else
      return fail("--policy: learned teammates need a build with LibTorch (HNS_WITH_TORCH=ON)");
#endif
    }
    check_file_output(o.out, spec_inputs(o.common, o.policy.value_or("")), o.common.overwrite, o.resume);
    check_writable(o.out);
    OutputLock lock(o.out);
    DatasetTarget target(o.out, o.common.overwrite, o.resume);
    const GuideSummary s = record_guidance(cfg, target.path(), target.resume(), teammates);
    target.commit();
    write_file_atomically(o.out + ".config.yaml", to_yaml(cfg));
    std::printf("guide: wrote %d episodes (%d kept from before), %d successful, %d interventions, %.0f s under human "
                "control%s -> %s\n",
                s.written, s.skipped, s.successes, s.interventions, s.human_seconds,
                s.stopped ? " (stopped: the episode in progress is kept, truncated; --resume starts the next)" : "", o.out.c_str());
    return 0;
  });
}

int run_eval(const EvalOptions& o) {
  return guarded([&]() -> int {
    std::vector<std::string> flags;
    if (o.setting) flags.push_back("eval.setting=" + *o.setting);
    if (o.seeds) flags.push_back("eval.seeds=" + std::to_string(*o.seeds));
    if (o.first_seed) flags.push_back("eval.first_seed=" + std::to_string(*o.first_seed));
    if (o.episodes) flags.push_back("eval.episodes=" + std::to_string(*o.episodes));
    if (o.policy) flags.push_back("eval.policy=" + *o.policy);
    if (o.team) flags.push_back("eval.team=" + *o.team);
    if (o.device) flags.push_back("train.device=" + *o.device);
    if (o.threads) flags.push_back("train.threads=" + std::to_string(*o.threads));
    if (o.precision) flags.push_back("eval.precision=" + *o.precision);
    if (o.op && !headless_operator(*o.op)) return fail("--operator '" + *o.op + "': eval takes scripted or planner");
    if (o.op) flags.push_back("guide.operator=" + *o.op);
    const Config cfg = resolve(o.common, flags);
    if (o.op && o.oracle) return fail("give --operator or --oracle, not both");
    Shard shard;
    try {
      if (o.shard) shard = parse_shard(*o.shard);
    } catch (const std::invalid_argument& e) {
      return fail(e.what());
    }
    if (!shard.whole() && !o.out) return fail("--shard: give --out for the part (hns merge joins the parts)");
    DeciderFactory guided = o.op ? operator_factory(cfg.guide) : DeciderFactory{};
    // The oracle drives every seeker through the learned-control path: heuristic team only.
    if (o.oracle) {
      if (cfg.eval.policy != "heuristic" || !cfg.eval.team.empty()) return fail("--oracle drives every seeker: leave out --policy/--team");
      guided = oracle_factory(*o.oracle);
    }
    const Setting& setting = cfg.eval.setting;
    // The team, its runs loaded before any output is opened.
    const TeamSpec team = o.oracle ? heuristic_team(setting, "oracle " + *o.oracle)
                                   : parse_team(cfg.eval.policy, cfg.eval.team, setting, policy_loader(cfg));
    std::optional<OutputLock> lock, rollouts_lock;
    if (o.out) {
      check_file_output(*o.out, spec_inputs(o.common, cfg.eval.policy), o.common.overwrite);
      check_writable(*o.out);
      lock.emplace(*o.out);
    }
    // --save-rollouts: every evaluated episode, written as it ends (OUT.partial,
    // renamed when the evaluation is complete).
    std::optional<DatasetTarget> rollouts;
    std::optional<DatasetWriter> rollout_writer;
    EpisodeSink keep;
    if (o.save_rollouts) {
      if (o.out && fs::weakly_canonical(*o.out) == fs::weakly_canonical(*o.save_rollouts))
        return fail("--save-rollouts and --out name the same file");
      check_file_output(*o.save_rollouts, spec_inputs(o.common, cfg.eval.policy), o.common.overwrite);
      check_writable(*o.save_rollouts);
      rollouts_lock.emplace(*o.save_rollouts);
      rollouts.emplace(*o.save_rollouts, o.common.overwrite, false, Resumable::No);
      rollout_writer.emplace(DatasetWriter::create(rollouts->path(), to_yaml(cfg)));
      // Episode names are per setting: seed k's episode i is number k * episodes + i.
      keep = [&](EpisodeRecord& record, int k) {
        record.index += k * cfg.eval.episodes;
        rollout_writer->write(record);
      };
    }
    EvalStats stats;
    EvalResult result = evaluate(cfg, team, guided, shard, keep, &stats);
    if (team.learned())
      std::printf("learned decisions: %ld in %.1f s = %.0f decisions/s\n", stats.decisions, stats.seconds,
                  stats.decisions / stats.seconds);
    result.guided = o.op.has_value();
    std::cout << format_table({result});
    if (result.guided) {
      double share = 0;
      for (const auto& s : result.seeds) share += s.human_share / result.seeds.size();
      std::printf("guided by the %s operator: human-controlled share of seeker-steps %.1f%%\n", o.op->c_str(), 100 * share);
    }
    if (o.out) write_file_atomically(*o.out, to_json(result, to_yaml(cfg)));
    if (rollout_writer) {
      rollout_writer->close();
      rollouts->commit();
      std::cout << "rollouts: " << *o.save_rollouts << " (hns replay " << *o.save_rollouts << " --episode K --video v.mp4)\n";
    }
    return 0;
  });
}

int run_merge(const MergeOptions& o) {
  return guarded([&]() -> int {
    auto ends_with = [](const std::string& s, const std::string& tail) {
      return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
    };
    size_t json = 0;
    for (const auto& in : o.inputs) json += ends_with(in, ".json");
    if (json != 0 && json != o.inputs.size()) return fail("merge: give all .h5 (collect shards) or all .json (eval parts)");
    check_distinct_inputs(o.inputs, "merge inputs", "given twice, its episodes would be merged twice");
    check_file_output(o.out, o.inputs, o.overwrite);
    check_writable(o.out);
    OutputLock lock(o.out);
    if (json) {
      write_file_atomically(o.out, merge_eval_json(o.inputs));
      std::cout << "merge: " << o.inputs.size() << " eval parts -> " << o.out << "\n";
      return 0;
    }
    DatasetTarget target(o.out, o.overwrite, false, Resumable::No);
    const DatasetMergeSummary s = merge_datasets(o.inputs, target.path());
    target.commit();
    std::cout << "merge: " << s.episodes << " episodes from " << o.inputs.size() << " files -> " << o.out;
    if (s.expected >= 0 && s.expected != s.episodes)
      std::cout << " (the config's collect has " << s.expected << ": " << s.expected - s.episodes << " not in the inputs)";
    std::cout << "\n";
    return 0;
  });
}

namespace {

// A dataset's episodes by setting: counts, successes, human share, steps.
void print_dataset_info(const std::string& path) {
  const DatasetReader reader(path);
  struct Tally {
    int episodes = 0, successes = 0, truncated = 0;
    long steps = 0, seeker_steps = 0, human_steps = 0;
  };
  std::map<std::string, Tally> by_setting;
  Tally all;
  for (const auto& name : reader.episodes()) {
    const EpisodeRecord r = reader.read(name);
    for (Tally* t : {&by_setting[r.setting.name()], &all}) {
      ++t->episodes;
      t->successes += r.success;
      t->truncated += r.truncated;
      t->steps += r.num_steps;
      t->seeker_steps += static_cast<long>(r.controller.size());
      for (uint8_t c : r.controller) t->human_steps += c == 1;
    }
  }
  auto line = [](const std::string& label, const Tally& t) {
    std::printf("  %-6s %5d episodes, %5.1f%% successful, %7ld decision steps, human share %.1f%%%s\n", label.c_str(),
                t.episodes, t.episodes ? 100.0 * t.successes / t.episodes : 0.0, t.steps,
                t.seeker_steps ? 100.0 * t.human_steps / t.seeker_steps : 0.0,
                t.truncated ? (", " + std::to_string(t.truncated) + " truncated").c_str() : "");
  };
  std::printf("dataset: %s (%.1f MiB, format hns-dataset v%d)\n", path.c_str(),
              static_cast<double>(fs::file_size(path)) / (1 << 20), kDatasetVersion);
  for (const auto& [setting, t] : by_setting) line(setting, t);
  if (by_setting.size() > 1) line("all", all);
}

// A train run folder: its method, each stage's progress and best validation loss.
void print_run_info(const std::string& dir) {
  Config cfg;
  apply_yaml(cfg, read_file(dir + "/config.yaml").value_or(""), dir + "/config.yaml");
  std::printf("run: %s (method %s)\n", dir.c_str(), cfg.train.method.c_str());
  // Epochs logged per stage, from metrics.csv.
  std::map<std::string, int> epochs;
  std::ifstream metrics(dir + "/metrics.csv");
  for (std::string row; std::getline(metrics, row);)
    if (row.rfind("stage,", 0) != 0 && !row.empty()) ++epochs[row.substr(0, row.find(','))];
  std::error_code ec;
  std::vector<std::string> stages;
  for (const auto& entry : fs::directory_iterator(dir + "/stages", ec)) stages.push_back(entry.path().filename());
  std::sort(stages.begin(), stages.end());
#ifdef HNS_WITH_TORCH
  // In the method's order.
  const auto order = method_stages(cfg.train.method, true);
  auto rank = [&](const std::string& st) { return std::find(order.begin(), order.end(), st) - order.begin(); };
  std::stable_sort(stages.begin(), stages.end(), [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
#endif
  for (const auto& stage : stages) {
    const std::string sdir = dir + "/stages/" + stage;
    const bool done = fs::exists(sdir + "/done");
    std::string best = "-";
#ifdef HNS_WITH_TORCH
    if (fs::exists(sdir + "/best.pt")) {
      // The header's best_val, from its one-line JSON.
      const std::string header = checkpoint_summary(sdir + "/best.pt");
      const auto at = header.find("\"best_val\":");
      if (at != std::string::npos) best = header.substr(at + 11, header.find_first_of(",}", at) - at - 11);
    }
#endif
    std::printf("  stage %-10s %-9s %3d epochs logged, best validation %s\n", stage.c_str(), done ? "done" : "unfinished",
                epochs[stage], best.c_str());
  }
  if (fs::exists(dir + "/distributed.csv")) std::printf("  trained with several ranks (distributed.csv)\n");
  std::printf("  policy: %s\n", fs::exists(dir + "/policy.pt") ? (dir + "/policy.pt").c_str() : "(not yet)");
}

}  // namespace

int run_info(const InfoOptions& o) {
  return guarded([&]() -> int {
    if (!fs::exists(o.path)) return fail(o.path + ": no such file or folder");
    if (fs::is_directory(o.path)) {
      if (!fs::exists(o.path + "/config.yaml")) return fail(o.path + ": not a train run folder (no config.yaml)");
      print_run_info(o.path);
      return 0;
    }
    // HDF5's signature opens every dataset file.
    std::ifstream probe(o.path, std::ios::binary);
    std::string signature(8, '\0');
    probe.read(signature.data(), 8);
    if (signature == std::string("\x89HDF\r\n\x1a\n", 8)) {
      print_dataset_info(o.path);
      return 0;
    }
#ifdef HNS_WITH_TORCH
    std::printf("checkpoint: %s\n  %s\n", o.path.c_str(), checkpoint_summary(o.path).c_str());
    return 0;
#else
    return fail(o.path + ": not an hns dataset (checkpoints need a build with LibTorch)");
#endif
  });
}

int run_bench_sim(const BenchSimOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common, {});
    if (o.episodes <= 0) return fail("--episodes must be positive");
    const SimBenchResult r = bench_sim(cfg.sim, setting_option(o.setting), static_cast<int>(o.episodes), static_cast<int>(o.seed));
    std::printf("bench sim: setting %s, %ld episodes, 1 thread\n", o.setting.c_str(), o.episodes);
    std::printf("physics_steps=%ld\nwall_seconds=%.3f\nsimulated_seconds=%.1f\n", r.physics_steps, r.wall_seconds,
                r.simulated_seconds);
    std::printf("steps_per_s=%.0f\nrealtime_factor=%.1f\n", r.steps_per_second(), r.realtime_factor());
    return 0;
  });
}

// A dataset's own config, then the command's --config and overrides on top.
Config dataset_config(const DatasetReader& reader, const CommonOptions& common) {
  Config base;
  apply_yaml(base, reader.config_yaml(), "the dataset's config");
  return load_configs(base, common.configs, common.overrides);
}

int run_replay(const ReplayCliOptions& o) {
  return guarded([&]() -> int {
    DatasetReader reader(o.data);
    if (o.episode < 0 || o.episode >= static_cast<long>(reader.episodes().size()))
      return fail(o.data + ": --episode " + std::to_string(o.episode) + " out of range (the file has " +
                  std::to_string(reader.episodes().size()) + " episodes)");
    if (o.size < 32 || o.fps <= 0) return fail("--size must be at least 32 and --fps positive");
    // Checked before allocating: a frame is size x size x 3 bytes, several are held.
    if (o.size > 8192)
      return fail("--size " + std::to_string(o.size) + ": a frame of " + std::to_string(o.size) + " x " +
                  std::to_string(o.size) + " pixels does not fit in memory; at most 8192");
    const Config cfg = dataset_config(reader, o.common);
    ReplayOptions options;
    options.view = o.view;
    options.size = static_cast<int>(o.size);
    options.fps = static_cast<int>(o.fps);
    options.video = o.video;
    options.frames_dir = o.frames;
    std::vector<std::string> inputs = spec_inputs(o.common);
    inputs.push_back(o.data);
    if (o.video) check_file_output(*o.video, inputs, o.common.overwrite);
    if (o.frames) check_folder_output(*o.frames, kReplayFramesMarker, inputs);
    if (o.video) check_writable(*o.video);
    // The folder's parent, through the name of the frames' temporary folder: a failed
    // replay leaves no folder it made.
    if (o.frames) {
      std::string dir = *o.frames;
      while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
      check_writable(dir + ".partial");
    }
    OutputLock lock(o.video ? *o.video : *o.frames);
    const std::string codec = replay_episode(reader.read(static_cast<size_t>(o.episode)), cfg, options);
    std::cout << "replay: " << reader.episodes()[o.episode] << " -> " << (o.video ? *o.video : *o.frames) << " ("
              << codec << ", " << o.fps << " frames/s)\n";
    return 0;
  });
}

// hns train's samples of one dataset in robomimic's layout (needs the learning module).
int export_robomimic_file(const std::string& data, const std::string& out, const Config& cfg, const ExportOptions& o) {
#ifdef HNS_WITH_TORCH
  const RobomimicSummary r = export_robomimic({data}, out, cfg, {o.target, o.actions == "metres"});
  std::cout << "export: " << r.demos << " demos (" << r.train << " train, " << r.valid << " valid), " << r.samples
            << " samples of " << cfg.observation.frames << " frames of " << cfg.observation.size << " x "
            << cfg.observation.size << ", actions = metres / " << r.action_scale << " (" << r.clipped
            << " values clipped) -> " << out << "\n";
  return 0;
#else
  (void)data, (void)out, (void)cfg, (void)o;
  return fail("--format robomimic needs a build with LibTorch (HNS_WITH_TORCH=ON): it draws hns train's samples");
#endif
}

int run_export(const ExportOptions& o) {
  return guarded([&]() -> int {
    DatasetReader reader(o.data);
    const bool robomimic = o.format == "robomimic";
    const long size = o.size.value_or(robomimic ? -1 : 156);
    if (o.size && (size < 32 || size > 2048)) return fail("--size must be in [32, 2048]");
    Config cfg = dataset_config(reader, o.common);
    if (robomimic && o.size) cfg.observation.size = static_cast<int>(size);  // checked above
    std::vector<std::string> inputs = spec_inputs(o.common);
    inputs.push_back(o.data);
    check_file_output(o.out, inputs, o.common.overwrite);
    check_writable(o.out);
    OutputLock lock(o.out);
    if (robomimic) return export_robomimic_file(o.data, o.out, cfg, o);
    export_observations(o.data, o.out, cfg, static_cast<int>(size));
    std::cout << "export: " << reader.episodes().size() << " episodes with obs/seeker_map -> " << o.out << "\n";
    return 0;
  });
}

int run_bench_env(const BenchEnvOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common, {});
    const Setting setting = setting_option(o.setting);
    if (o.steps <= 0) return fail("--steps must be positive");
    std::printf("bench env: setting %s, %ldx%ld maps, %d-frame stacks, %ld decision steps per arena\n", o.setting.c_str(),
                static_cast<long>(cfg.observation.size), static_cast<long>(cfg.observation.size),
                cfg.observation.frames, o.steps);
    for (long n : o.envs) {
      if (n <= 0) return fail("--envs: every count must be positive");
      const EnvBenchResult r = bench_env(cfg, setting, static_cast<int>(n), static_cast<int>(o.steps), static_cast<int>(o.threads));
      std::printf("envs=%d threads=%d agent_steps=%ld seconds=%.3f agent_steps_per_s=%.0f\n", r.envs, r.threads,
                  r.agent_steps, r.seconds, r.agent_steps_per_s());
    }
    return 0;
  });
}

int run_bench_render(const BenchRenderOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common, {"observation.size=" + std::to_string(o.size)});
    if (o.episodes <= 0) return fail("--episodes must be positive");
    const RenderBenchResult r = bench_render(cfg, setting_option(o.setting), static_cast<int>(o.episodes));
    const double total = r.sim_seconds + r.render_seconds;
    std::printf("bench render: setting %s, %ld episodes, %ldx%ld maps, %d-frame stacks, 1 thread\n", o.setting.c_str(),
                o.episodes, o.size, o.size, cfg.observation.frames);
    std::printf("observations=%ld\nsim_seconds=%.3f (%.1f%%)\nrender_seconds=%.3f (%.1f%%)\n", r.observations,
                r.sim_seconds, 100 * r.sim_seconds / total, r.render_seconds, 100 * r.render_seconds / total);
    std::printf("render_only_obs_per_s=%.0f\nobs_per_s=%.0f\n", r.render_only_per_second(), r.obs_per_second());
    return 0;
  });
}

#ifdef HNS_WITH_TORCH
namespace {

// A whole number from a flag or, failing that, an environment variable.
std::optional<long> flag_or_env(const std::optional<long>& flag, const char* variable) {
  if (flag) return flag;
  const char* value = std::getenv(variable);
  if (!value || !*value) return std::nullopt;
  char* end = nullptr;
  const long number = std::strtol(value, &end, 10);
  if (*end != '\0') throw std::invalid_argument(std::string("$") + variable + "='" + value + "' is not a whole number");
  return number;
}

// --world-size/--rank/--master, else torchrun's variables.
DistSpec distributed_spec(const TrainOptions& o) {
  DistSpec d;
  d.world_size = static_cast<int>(flag_or_env(o.world_size, "WORLD_SIZE").value_or(1));
  d.rank = static_cast<int>(flag_or_env(o.rank, "RANK").value_or(0));
  d.timeout_s = o.dist_timeout;
  // torchrun's static rendezvous keeps the store in its agent: every rank is a client.
  if (const char* agent = std::getenv("TORCHELASTIC_USE_AGENT_STORE")) d.external_store = std::string(agent) == "True";
  if (const char* addr = std::getenv("MASTER_ADDR"); addr && *addr) d.master_addr = addr;
  if (const auto port = flag_or_env(std::nullopt, "MASTER_PORT")) d.master_port = static_cast<int>(*port);
  if (o.master) {
    const auto colon = o.master->rfind(':');
    if (colon == std::string::npos || colon == 0) throw std::invalid_argument("--master '" + *o.master + "': give HOST:PORT");
    d.master_addr = o.master->substr(0, colon);
    d.master_port = std::atoi(o.master->c_str() + colon + 1);
  }
  if (d.world_size < 1) throw std::invalid_argument("--world-size must be at least 1");
  if (d.rank < 0 || d.rank >= d.world_size)
    throw std::invalid_argument("--rank " + std::to_string(d.rank) + ": give 0.." + std::to_string(d.world_size - 1));
  if (d.master_port < 1 || d.master_port > 65535) throw std::invalid_argument("--master: the port must be 1..65535");
  if (d.timeout_s <= 0) throw std::invalid_argument("--dist-timeout must be positive");
  return d;
}

}  // namespace
#endif

int run_train(const TrainOptions& o) {
#ifdef HNS_WITH_TORCH
  return guarded([&]() -> int {
    std::vector<std::string> flags;
    if (o.method) flags.push_back("train.method=" + *o.method);
    if (o.device) flags.push_back("train.device=" + *o.device);
    if (o.threads) flags.push_back("train.threads=" + std::to_string(*o.threads));
    if (o.epochs) flags.push_back("train.epochs=" + std::to_string(*o.epochs));
    if (o.finetune_epochs) flags.push_back("train.finetune_epochs=" + std::to_string(*o.finetune_epochs));
    if (o.batch) flags.push_back("train.batch=" + std::to_string(*o.batch));
    if (o.lr) {
      std::ostringstream lr;
      lr.precision(17);
      lr << *o.lr;
      flags.push_back("train.lr=" + lr.str());
    }
    TrainRequest request;
    request.cfg = resolve(o.common, flags);
    request.overrides = flags;
    request.overrides.insert(request.overrides.end(), o.common.overrides.begin(), o.common.overrides.end());
    request.heuristic = o.data;
    request.human = o.human;
    request.out = o.out;
    if (o.from) request.from = split_list(*o.from);
    request.resume = o.resume;
    request.no_finetune = o.no_finetune;
    try {
      request.dist = distributed_spec(o);
    } catch (const std::invalid_argument& e) {
      return fail(e.what());
    }
    check_device(request.cfg.train.device);
    check_train_request(request);
    // Inputs distinct, and none of them in or under the run folder.
    std::vector<std::string> inputs = o.data;
    inputs.insert(inputs.end(), o.human.begin(), o.human.end());
    check_distinct_inputs(inputs, "--data/--human", "given twice, its episodes would be both trained on and validated on");
    for (const auto& extra : spec_inputs(o.common)) inputs.push_back(extra);
    // Only rank 0 writes the run folder: the others neither check nor lock it.
    const bool writer = request.dist.writer();
    if (writer) check_folder_output(o.out, "config.yaml", inputs);
    // Every input is checked before any work.
    const bool needs_heuristic = !(o.from || o.resume);
    if (needs_heuristic && o.data.empty()) return fail("--data: give the D_heuristic dataset(s)");
    for (const auto& path : o.data) DatasetReader check(path);
    for (const auto& path : o.human) DatasetReader check(path);
    for (const auto& run : request.from)
      if (!fs::is_directory(run)) return fail("--from " + run + ": no such run folder");
    std::optional<OutputLock> lock;
    if (writer) {
      check_writable(o.out + "/config.yaml");
      lock.emplace(o.out);
    }
    const std::string policy = train(request);
    if (writer) std::cout << "train: " << request.cfg.train.method << " -> " << policy << "\n";
    return 0;
  });
#else
  (void)o;
  return fail("hns train needs a build with LibTorch (HNS_WITH_TORCH=ON)");
#endif
}

int run_bench_train(const BenchTrainOptions& o) {
#ifdef HNS_WITH_TORCH
  return guarded([&]() -> int {
    std::vector<std::string> flags;
    if (o.threads) flags.push_back("train.threads=" + std::to_string(*o.threads));
    const Config cfg = resolve(o.common, flags);
    std::string data = o.data.value_or("");
    if (data.empty()) {
      // A small fresh dataset: 3v3 heuristic episodes.
      data = (fs::temp_directory_path() / ("hns_bench_train_" + std::to_string(::getpid()) + ".h5")).string();
      Config c = cfg;
      c.collect.settings = "3v3";
      c.collect.episodes = static_cast<int>(o.episodes);
      collect(c, data, false);
    }
    const int threads = resolve_jobs(cfg.train.threads);
    std::printf("bench train: ResNet-18 (20-channel input), batch %d, %d threads, IL-Long target\n", cfg.train.batch,
                threads);
    for (long size : o.sizes) {
      const TrainBenchResult r = bench_train(cfg, data, static_cast<int>(size), static_cast<int>(o.steps),
                                             static_cast<int>(o.episodes), o.samples == "stream");
      std::printf("size %ld: %ld samples drawn at %.0f/s; train %.1f samples/s (network + batching), %.1f "
                  "(network alone, prepared batches); inference %.1f samples/s\n",
                  size, r.samples, r.render_per_s(), r.train_per_s(), r.network_per_s(), r.infer_per_s());
      std::printf("train_samples_per_s_%ld=%.2f\nnetwork_train_samples_per_s_%ld=%.2f\n"
                  "end_to_end_train_samples_per_s_%ld=%.2f\ninfer_samples_per_s_%ld=%.2f\n",
                  size, r.train_per_s(), size, r.network_per_s(), size, r.end_to_end_per_s(), size, r.infer_per_s());
      if (o.samples == "stream")
        std::printf("stream_train_samples_per_s_%ld=%.2f\nstream_vs_memory_train_%ld=%.3f\nstream_render_samples_per_s_%ld=%.2f\n",
                    size, r.stream_train_per_s(), size, r.stream_train_per_s() / r.train_per_s(), size,
                    r.stream_render_per_s());
    }
    if (!o.data) fs::remove(data);
    return 0;
  });
#else
  (void)o;
  return fail("hns bench train needs a build with LibTorch (HNS_WITH_TORCH=ON)");
#endif
}

int run_bench_infer(const BenchInferOptions& o) {
#ifdef HNS_WITH_TORCH
  return guarded([&]() -> int {
    std::vector<std::string> flags;
    if (o.threads) flags.push_back("train.threads=" + std::to_string(*o.threads));
    const Config cfg = resolve(o.common, flags);
    if (o.batch < 1) return fail("--batch must be at least 1");
    const InferBenchResult r =
        bench_infer(cfg, o.policy, o.data, static_cast<int>(o.batch), static_cast<int>(o.episodes));
    if (r.samples == 0) return fail(o.data + ": no samples in the first " + std::to_string(o.episodes) + " episodes");
    std::printf("bench infer: %s on %ld stacks of %s, batch %d, %d threads\n", o.policy.c_str(), r.samples,
                o.data.c_str(), static_cast<int>(o.batch), resolve_jobs(cfg.train.threads));
    std::printf("fp32_per_s=%.1f\nbf16_per_s=%.1f\nbf16_speedup=%.2f\n", r.fp32_per_s, r.bf16_per_s,
                r.bf16_per_s / r.fp32_per_s);
    std::printf("target_gap_mean_m=%.4f\ntarget_gap_max_m=%.4f\n", r.mean_gap_m, r.max_gap_m);
    std::printf("fp32_direct_per_s=%.1f\ndense_small_convs_speedup=%.2f\ndense_target_gap_max_m=%.6f\n",
                r.fp32_direct_per_s, r.fp32_per_s / r.fp32_direct_per_s, r.direct_max_gap_m);
    return 0;
  });
#else
  (void)o;
  return fail("hns bench infer needs a build with LibTorch (HNS_WITH_TORCH=ON)");
#endif
}

int run_gradcam(const GradcamOptions& o) {
#ifdef HNS_WITH_TORCH
  return guarded([&]() -> int {
    DatasetReader reader(o.data);
    const Config cfg = dataset_config(reader, o.common);
    if (o.every <= 0) return fail("--every must be positive");
    std::vector<std::string> inputs = spec_inputs(o.common, o.policy);
    inputs.push_back(o.data);
    check_folder_output(o.out, kGradcamMarker, inputs);
    // A folder this run makes goes again if the run fails (a full disk): no empty or
    // partial output is left.
    RemoveOnFailure fresh_folder{fs::exists(o.out) ? "" : o.out};
    check_writable(o.out + "/x.png");
    OutputLock lock(o.out);
    GradcamRequest r{o.policy, o.data, static_cast<int>(o.episode), static_cast<int>(o.seeker), o.out,
                     static_cast<int>(o.every)};
    // Marked first: a run stopped part-way (a full disk) leaves a folder a rerun may write into.
    write_file_atomically(o.out + "/" + kGradcamMarker, "overlays written by hns analyze gradcam\n");
    const int n = gradcam(r, cfg);
    fresh_folder.done = true;
    std::cout << "gradcam: " << n << " overlays -> " << o.out << "\n";
    return 0;
  });
#else
  (void)o;
  return fail("hns analyze gradcam needs a build with LibTorch (HNS_WITH_TORCH=ON)");
#endif
}

int run_analyze_targets(const AnalyzeTargetsOptions& o) {
#ifdef HNS_WITH_TORCH
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common, {});
    const TargetReport r = analyze_targets(o.policy, o.data, cfg, o.all_episodes);
    std::printf("targets: %ld samples of %d %s episodes\n", r.samples, r.episodes, o.all_episodes ? "" : "held-out");
    std::printf("error_m=%.3f mse_per_coordinate=%.3f cos_true=%.3f within_90deg=%.3f cos_past=%.3f "
                "label_cos_past=%.3f\n",
                r.error_m, r.mse_per_coordinate, r.cos_true, r.within_90deg, r.cos_past, r.cos_true_past);
    return 0;
  });
#else
  (void)o;
  return fail("hns analyze targets needs a build with LibTorch (HNS_WITH_TORCH=ON)");
#endif
}

int run_analyze_guidance(const AnalyzeGuidanceOptions& o) {
#ifdef HNS_WITH_TORCH
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common, {});
    const GuidanceReport r = analyze_guidance(o.before, o.after, o.data, cfg);
    std::printf("guidance: %ld human-controlled seeker-steps (of %ld) in %d episodes\n", r.human_samples, r.steps,
                r.episodes);
    std::printf("labels: within_45deg_of_operator=%.3f\n", r.label_within_45deg);
    for (const auto& [name, side] : {std::pair{"before", r.before}, std::pair{"after", r.after}})
      std::printf("%s: error_m=%.3f within_45deg_of_operator=%.3f cos_operator=%.3f\n", name, side.error_m,
                  side.within_45deg, side.cos_operator);
    return 0;
  });
#else
  (void)o;
  return fail("hns analyze guidance needs a build with LibTorch (HNS_WITH_TORCH=ON)");
#endif
}

int run_config(const CommonOptions& o) {
  return guarded([&]() -> int {
    std::cout << to_yaml(resolve(o, {}));
    return 0;
  });
}

}  // namespace hns::cli
