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
#include "hns/serve/serve.hpp"
#include "outputs.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace hns::cli {

int run_collect(const CollectOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common);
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
      if (!has_learning()) return fail("collect.policy: learned seekers need a build with LibTorch (HNS_WITH_TORCH=ON)");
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

namespace {
// Marks a folder `hns guide --serve` made (its participants' files).
constexpr const char* kServeMarker = ".hns-guide-serve";

// --participants a,b,c as ids, an empty one ("a,,b", "a,") kept for the check to name.
std::vector<std::string> participant_ids(const GuideOptions& o) {
  if (!o.participants) return {};
  std::vector<std::string> ids = split_list(*o.participants);
  if (o.participants->empty() || o.participants->back() == ',') ids.push_back("");
  return ids;
}

// `hns guide --serve`: the folder checked and marked, the resolved config beside the
// participants' files, then the server until SIGINT/SIGTERM.
int serve_study(const Config& cfg, const GuideOptions& o, const std::vector<std::string>& inputs,
                const DeciderFactory& teammates) {
  ServeOptions options;
  std::tie(options.host, options.port) = parse_serve_address(*o.serve);
  options.out_dir = o.out;
  options.practice = static_cast<int>(o.practice);
  options.minutes = o.minutes;
  options.max_participants = static_cast<int>(o.max_participants);
  options.participants = participant_ids(o);
  options.overwrite = o.common.overwrite;
  check_folder_output(o.out, kServeMarker, inputs);
  const bool ours = std::filesystem::exists(std::filesystem::path(o.out) / kServeMarker);
  if (ours && !o.resume && !o.common.overwrite)
    return fail("--out " + o.out + ": a served study's folder already: --resume continues its participants' files, "
                "--overwrite replaces each as its participant joins");
  // The folder, its marker and the resolved config once the address is bound.
  std::optional<OutputLock> lock;
  const auto make_folder = [&] {
    std::filesystem::create_directories(o.out);
    lock.emplace((std::filesystem::path(o.out) / "server").string());
    write_file_atomically((std::filesystem::path(o.out) / kServeMarker).string(), "hns guide --serve\n");
    write_file_atomically((std::filesystem::path(o.out) / "config.yaml").string(), to_yaml(cfg));
  };
  const int participants = serve_guidance(cfg, options, teammates, make_folder);
  std::printf("guide: served %d participants -> %s\n", participants, o.out.c_str());
  return 0;
}
}  // namespace

int run_guide(const GuideOptions& o) {
  return guarded([&]() -> int {
    Config cfg = resolve(o.common);
    if (o.serve && o.replay) return fail("--serve and --replay: one at a time");
    // A served session is always a person's, whatever operator the profile's headless runs use.
    if (o.serve && cfg.guide.operator_kind != OperatorKind::Human) {
      std::printf("guide: --serve is a person's session: guide.operator %s -> human\n",
                  choice_name(cfg.guide.operator_kind).c_str());
      cfg.guide.operator_kind = OperatorKind::Human;
    }
    if (o.replay && cfg.guide.operator_kind != OperatorKind::Human)
      return fail("--replay is a person's session: guide.operator must be human");
    if (!o.serve && (o.practice != 0 || o.minutes != 0)) return fail("--practice and --minutes need --serve");
    if (o.practice < 0 || o.practice > 1000 || o.minutes < 0 || o.max_participants < 1)
      return fail("--practice must be 0-1000, --minutes at least 0, --max-participants at least 1");
    if (!o.serve && o.participants) return fail("--participants needs --serve");
    const std::string listed = participant_list_problem(participant_ids(o), static_cast<int>(o.max_participants));
    if (!listed.empty()) return fail(listed);
    if (cfg.guide.operator_kind == OperatorKind::Human && !o.serve && !o.replay) {
      const std::string problem = display_problem();
      if (!problem.empty()) return fail(problem);
    }
    DeciderFactory teammates;
    if (o.policy && *o.policy != "heuristic") {
      teammates = policy_teammates(cfg, parse_team(*o.policy, "", cfg.guide.setting, policy_loader(cfg)));
    }
    std::vector<std::string> inputs = spec_inputs(o.common, o.policy.value_or(""));
    if (o.replay) inputs.push_back(*o.replay);
    if (o.serve) return serve_study(cfg, o, inputs, teammates);
    check_file_output(o.out, inputs, o.common.overwrite, o.resume);
    check_writable(o.out);
    OutputLock lock(o.out);
    DatasetTarget target(o.out, o.common.overwrite, o.resume);
    const GuideSummary s = record_guidance(cfg, target.path(), target.resume(), teammates, o.replay.value_or(""));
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
    // --operator is guide.operator, and more: eval takes only the headless operators.
    const std::optional<std::string>& op_text = flag_text(o.common, "--operator");
    const auto op = op_text ? parse_choice<OperatorKind>(*op_text) : std::nullopt;
    if (op_text && !(op && headless_operator(*op)))
      return fail("--operator '" + *op_text + "': eval takes scripted or planner");
    const Config cfg = resolve(o.common);
    if (op_text && o.oracle) return fail("give --operator or --oracle, not both");
    Shard shard;
    try {
      if (o.shard) shard = parse_shard(*o.shard);
    } catch (const std::invalid_argument& e) {
      return fail(e.what());
    }
    if (!shard.whole() && !o.out) return fail("--shard: give --out for the part (hns merge joins the parts)");
    DeciderFactory guided = op_text ? operator_factory(cfg.guide, cfg.observation) : DeciderFactory{};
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
    result.guided = op_text.has_value();
    std::cout << format_table({result}) << format_collaboration(result);
    if (result.guided) {
      double share = 0;
      for (const auto& s : result.seeds) share += s.human_share / result.seeds.size();
      std::printf("guided by the %s operator: human-controlled share of seeker-steps %.1f%%\n", op_text->c_str(),
                  100 * share);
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
  std::printf("run: %s (method %s)\n", dir.c_str(), choice_name(cfg.train.method).c_str());
  // The arithmetic it trained in (train.precision as resolved on the machine that began it).
  // A run from before train.precision trained in fp32 (its config gives the default).
  const auto precision = read_file(dir + "/precision.txt");
  std::printf("  precision: %s (train.precision=%s)\n",
              precision ? precision->substr(0, precision->find('\n')).c_str() : choice_name(cfg.train.precision).c_str(),
              choice_name(cfg.train.precision).c_str());
  // Epochs logged per stage, from metrics.csv.
  std::map<std::string, int> epochs;
  std::ifstream metrics(dir + "/metrics.csv");
  for (std::string row; std::getline(metrics, row);)
    if (row.rfind("stage,", 0) != 0 && !row.empty()) ++epochs[row.substr(0, row.find(','))];
  std::error_code ec;
  std::vector<std::string> stages;
  for (const auto& entry : fs::directory_iterator(dir + "/stages", ec)) stages.push_back(entry.path().filename());
  std::sort(stages.begin(), stages.end());
  // In the method's order (file order without LibTorch).
  const auto order = method_stage_order(cfg.train.method);
  auto rank = [&](const std::string& st) { return std::find(order.begin(), order.end(), st) - order.begin(); };
  std::stable_sort(stages.begin(), stages.end(), [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
  for (const auto& stage : stages) {
    const std::string sdir = dir + "/stages/" + stage;
    const bool done = fs::exists(sdir + "/done");
    std::string best = "-";
    // The header's best_val, from its one-line JSON.
    if (const auto header = fs::exists(sdir + "/best.pt") ? checkpoint_header(sdir + "/best.pt") : std::nullopt) {
      const auto at = header->find("\"best_val\":");
      if (at != std::string::npos) best = header->substr(at + 11, header->find_first_of(",}", at) - at - 11);
    }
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
    const auto header = checkpoint_header(o.path);
    if (!header) return fail(o.path + ": not an hns dataset (checkpoints need a build with LibTorch)");
    std::printf("checkpoint: %s\n  %s\n", o.path.c_str(), header->c_str());
    return 0;
  });
}

int run_bench_serve(const BenchServeOptions& o) {
  return guarded([&]() -> int {
    Config cfg = resolve(o.common);
    cfg.guide.setting = setting_option(o.setting);
    if (o.seconds <= 0 || o.sessions.empty()) return fail("--seconds must be positive and --sessions not empty");
    std::vector<int> sessions;
    for (long n : o.sessions) {
      if (n < 1 || n > 64) return fail("--sessions: " + std::to_string(n) + " is not 1-64");
      sessions.push_back(static_cast<int>(n));
    }
    bench_serve(cfg, sessions, o.seconds);
    return 0;
  });
}

int run_bench_sim(const BenchSimOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common);
    if (o.episodes <= 0) return fail("--episodes must be positive");
    const SimBenchResult r = bench_sim(cfg.sim, setting_option(o.setting), static_cast<int>(o.episodes), static_cast<int>(o.seed));
    std::printf("bench sim: setting %s, %ld episodes, 1 thread\n", o.setting.c_str(), o.episodes);
    std::printf("physics_steps=%ld\nwall_seconds=%.3f\nsimulated_seconds=%.1f\n", r.physics_steps, r.wall_seconds,
                r.simulated_seconds);
    std::printf("steps_per_s=%.0f\nrealtime_factor=%.1f\n", r.steps_per_second(), r.realtime_factor());
    return 0;
  });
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
    const Config cfg = resolve(o.common);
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
    const Config cfg = resolve(o.common);  // --size is observation.size
    if (o.episodes <= 0) return fail("--episodes must be positive");
    const RenderBenchResult r = bench_render(cfg, setting_option(o.setting), static_cast<int>(o.episodes));
    const double total = r.sim_seconds + r.render_seconds;
    std::printf("bench render: setting %s, %ld episodes, %dx%d maps, %d-frame stacks, 1 thread\n", o.setting.c_str(),
                o.episodes, cfg.observation.size, cfg.observation.size, cfg.observation.frames);
    std::printf("observations=%ld\nsim_seconds=%.3f (%.1f%%)\nrender_seconds=%.3f (%.1f%%)\n", r.observations,
                r.sim_seconds, 100 * r.sim_seconds / total, r.render_seconds, 100 * r.render_seconds / total);
    std::printf("render_only_obs_per_s=%.0f\nobs_per_s=%.0f\n", r.render_only_per_second(), r.obs_per_second());
    return 0;
  });
}

int run_config(const CommonOptions& o) {
  return guarded([&]() -> int {
    std::cout << to_yaml(resolve_run(o));
    return 0;
  });
}

}  // namespace hns::cli
