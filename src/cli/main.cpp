// hns: the single executable. The command table below is the whole command line:
// each entry names a command, says what it does, adds its flags and runs it. A new
// command is one entry (and its run_ function in commands.cpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <regex>
#include <cstdlib>
#include <functional>
#include <memory>
#include <type_traits>

#include "commands.hpp"
#include "openmp_policy.hpp"
#include "support.hpp"

using namespace hns::cli;

namespace {

void add_common(CLI::App* cmd, CommonOptions& c) {
  cmd->add_option("--config", c.configs, "YAML experiment config; repeat it to compose files in order (later keys win)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  bind_key(*cmd, "--jobs", "run.jobs", c, "worker threads (0 = all cores)");
}

// --overwrite, for the commands that write an output file.
void add_overwrite(CLI::App* cmd, CommonOptions& c) {
  cmd->add_flag("--overwrite", c.overwrite, "replace an existing output (it stays as it was until the new one is complete)");
}

// Trailing key.path=value overrides: added after a command's own positionals.
void add_overrides(CLI::App* cmd, CommonOptions& c) {
  cmd->add_option("overrides", c.overrides, "trailing key.path=value overrides");
}

// A multi-value flag swallows what follows it: `--data a.h5 b.h5 train.subset=0.05`
// hands the trailing key.path=value items back to the overrides.
void reclaim_overrides(std::vector<std::string>& values, std::vector<std::string>& overrides) {
  static const std::regex override_item("^[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)+=.*");
  std::vector<std::string> kept;
  for (auto& v : values) (std::regex_match(v, override_item) ? overrides : kept).push_back(v);
  values = kept;
}

// What a command takes beside its own flags.
enum Traits : unsigned {
  kConfig = 1,     // --config and --jobs
  kOverrides = 2,  // trailing key.path=value overrides
  kOverwrite = 4,  // --overwrite (it writes an output)
};
constexpr unsigned kStandard = kConfig | kOverrides;

template <class O>
CommonOptions& common_of(O& o) {
  if constexpr (std::is_same_v<O, CommonOptions>)
    return o;
  else
    return o.common;
}

struct Command {
  std::string group;  // "" for a top-level command, else "bench" or "analyze"
  std::string name, help;
  // Adds the command's flags to its app; returns what runs it once parsed.
  std::function<std::function<int()>(CLI::App&)> define;
};

template <class O>
Command command(std::string group, std::string name, std::string help, unsigned traits,
                std::function<void(CLI::App&, O&)> flags, std::function<int(O&)> run) {
  auto define = [traits, flags, run](CLI::App& app) -> std::function<int()> {
    auto o = std::make_shared<O>();
    if constexpr (std::is_same_v<O, CommonOptions> || requires { o->common; }) {
      if (traits & kConfig) add_common(&app, common_of(*o));
      flags(app, *o);
      // After the command's own positionals (replay's and export's dataset).
      if (traits & kOverrides) add_overrides(&app, common_of(*o));
      if (traits & kOverwrite) add_overwrite(&app, common_of(*o));
    } else {
      flags(app, *o);
    }
    return [o, run] { return run(*o); };
  };
  return {std::move(group), std::move(name), std::move(help), std::move(define)};
}

const std::vector<std::pair<std::string, std::string>> kGroups = {
    {"bench", "benchmarks that print their figures"},
    {"analyze", "the paper's analyses"},
};

std::vector<Command> command_table() {
  return {
      command<CollectOptions>(
          "", "collect", "collect heuristic-team episodes into an hns dataset", kStandard | kOverwrite,
          [](CLI::App& c, CollectOptions& o) {
            bind_key(c, "--setting", "collect.settings", o.common, "one setting, e.g. 3v3");
            bind_key(c, "--settings", "collect.settings", o.common, "comma list (2v1,3v3) or 'all' (the 10 settings)");
            bind_key(c, "--episodes", "collect.episodes", o.common,
                     "episodes per setting (collect.episodes; eval's --episodes counts per seed)");
            bind_key(c, "--seed", "collect.seed", o.common, "run seed");
            c.add_option("--out", o.out, "output .h5")->required();
            c.add_flag("--resume", o.resume, "complete an interrupted dataset");
            bind_key(c, "--policy", "collect.policy", o.common,
                     "heuristic, or a run folder whose policy drives every seeker (aggregation)");
            bind_key(c, "--team", "collect.team", o.common, "k+m split when --policy names several runs");
            bind_key(c, "--label", "collect.label", o.common,
                     "none, or rollout: store the heuristic team's rollout from every state");
            c.add_option("--shard", o.shard, "K/N: only the episodes of shard K of N (K in 0..N-1); hns merge joins them");
          },
          run_collect),
      command<EvalOptions>(
          "", "eval", "success rates over evaluation seeds", kStandard | kOverwrite,
          [](CLI::App& e, EvalOptions& o) {
            bind_key(e, "--setting", "eval.setting", o.common, "NvM");
            bind_key(e, "--seeds", "eval.seeds", o.common, "number of seeds");
            bind_key(e, "--first-seed", "eval.first_seed", o.common, "first evaluation seed");
            bind_key(e, "--episodes", "eval.episodes", o.common,
                     "episodes per seed (eval.episodes; collect's --episodes counts per setting)");
            bind_key(e, "--policy", "eval.policy", o.common, "heuristic");
            bind_key(e, "--team", "eval.team", o.common, "k+m split of a mixed team");
            e.add_option("--out", o.out, "output .json");
            bind_key(e, "--device", "train.device", o.common, "cpu or cuda (learned policies)");
            bind_key(e, "--precision", "eval.precision", o.common,
                     "fp32, bf16 or int8 forward passes of learned policies (eval.precision, fp32)");
            // Read by eval too: only the headless operators, and a guided evaluation's report.
            bind_key(e, "--operator", "guide.operator", o.common,
                     "scripted or planner: guided teams (that headless operator intervenes)");
            e.add_option("--save-rollouts", o.save_rollouts,
                         "write the evaluated episodes as an hns dataset (learned seekers: controller 2) for hns replay");
            e.add_option("--shard", o.shard, "K/N: only the episodes of shard K of N (K in 0..N-1); hns merge joins the JSONs");
            e.add_option("--oracle", o.oracle,
                         "rollout:K: every seeker is sent where the heuristic team would be K decision steps later");
            bind_key(e, "--threads", "train.threads", o.common, "torch intra-op threads (0 = all cores)");
          },
          run_eval),
      command<GuideOptions>(
          "", "guide", "record single-human guidance (D_human) in a real-time window", kStandard | kOverwrite,
          [](CLI::App& g, GuideOptions& o) {
            bind_key(g, "--setting", "guide.setting", o.common, "NvM");
            bind_key(g, "--episodes", "guide.episodes", o.common,
                     "episodes to record, of the one setting (guide.episodes)");
            bind_key(g, "--seed", "guide.seed", o.common, "run seed");
            bind_key(g, "--operator", "guide.operator", o.common, "human (the window), scripted or planner (headless)");
            g.add_option("--policy", o.policy, "the other seekers' policy: heuristic (default) or a run folder");
            bind_key(g, "--time-scale", "guide.time_scale", o.common, "window speed, 1 = real time");
            g.add_option("--out", o.out, "output .h5 (--serve: a folder, one file per participant)")->required();
            g.add_flag("--resume", o.resume, "complete an interrupted recording (--serve: participants continue their files)");
            g.add_option("--serve", o.serve,
                         "[HOST:]PORT: serve the session to web browsers instead of the window (HOST 127.0.0.1 unless "
                         "given; one session per participant)");
            g.add_option("--practice", o.practice, "--serve: practice episodes before the timed block (a separate file)");
            g.add_option("--minutes", o.minutes,
                         "--serve: the timed block's length in minutes of play (0: --episodes episodes; the paper 40)");
            g.add_option("--max-participants", o.max_participants, "--serve: participants one server takes");
            g.add_option("--participants", o.participants,
                         "--serve: the study's participant ids (comma-separated): each gets their own link, only "
                         "they may join, and the experimenter's page lists them from the start");
            g.add_option("--replay", o.replay,
                         "a D_human file of a person's sessions: play its episodes again with their recorded keys and "
                         "clicks (the same bytes out)");
          },
          run_guide),
      command<TrainOptions>(
          "", "train", "train a method's stages (IL, IL-Long, PE-N, PE-H, PE-T, fine-tuning)", kStandard,
          [](CLI::App& t, TrainOptions& o) {
            bind_key(t, "--method", "train.method", o.common, "il, il-long, il-ft, il-long-ft, pe-n, pe-h, pe-t");
            t.add_option("--data", o.data, "D_heuristic dataset(s)")->delimiter(',');
            t.add_option("--human", o.human, "D_human dataset(s) (fine-tuning)")->delimiter(',');
            t.add_option("--out", o.out, "run folder")->required();
            t.add_option("--from", o.from, "reuse finished stages of other run folders (comma-separated, first match wins)");
            t.add_flag("--resume", o.resume, "continue a killed run");
            t.add_flag("--no-finetune", o.no_finetune, "a PE method's D_heuristic stages only (no --human)");
            bind_key(t, "--device", "train.device", o.common, "cpu or cuda");
            bind_key(t, "--threads", "train.threads", o.common, "torch intra-op threads (0 = all cores)");
            bind_key(t, "--epochs", "train.epochs", o.common, "epochs of the D_heuristic stages (train.epochs, 150)");
            bind_key(t, "--finetune-epochs", "train.finetune_epochs", o.common,
                     "epochs of the fine-tuning stage (train.finetune_epochs, 50)");
            bind_key(t, "--lr", "train.lr", o.common, "Adam learning rate (train.lr, 0.001)");
            bind_key(t, "--batch", "train.batch", o.common,
                     "global batch size; fine-tuning: per half (train.batch, 128)");
            t.add_option("--world-size", o.world_size, "processes of a distributed run (default: $WORLD_SIZE, else 1)");
            t.add_option("--rank", o.rank, "this process's rank, 0 writes the run folder (default: $RANK, else 0)");
            t.add_option("--master", o.master,
                         "HOST:PORT of rank 0's rendezvous (default: $MASTER_ADDR:$MASTER_PORT, else 127.0.0.1:29500)");
            t.add_option("--dist-timeout", o.dist_timeout,
                         "seconds a rank waits for the others (rendezvous and every collective; default 120)");
          },
          [](TrainOptions& o) {
            // A multi-value flag swallows the trailing overrides: hand them back.
            reclaim_overrides(o.data, o.common.overrides);
            reclaim_overrides(o.human, o.common.overrides);
            return run_train(o);
          }),
      command<BenchSimOptions>(
          "bench", "sim", "physics steps/s and real-time factor on one core", kStandard,
          [](CLI::App& b, BenchSimOptions& o) {
            b.add_option("--setting", o.setting, "NvM");
            b.add_option("--episodes", o.episodes, "episodes to run");
            b.add_option("--seed", o.seed, "bench seed");
          },
          run_bench_sim),
      command<BenchRenderOptions>(
          "bench", "render", "seeker observations/s on one core, sim vs render time", kStandard,
          [](CLI::App& b, BenchRenderOptions& o) {
            b.add_option("--setting", o.setting, "NvM");
            b.add_option("--episodes", o.episodes, "episodes to run");
            // The bench's own default, over the config's.
            bind_key(b, "--size", "observation.size", o.common, "map size in pixels", "156");
          },
          run_bench_render),
      command<BenchEnvOptions>(
          "bench", "env", "environment agent steps/s of n arenas on C++ threads (Python's VecEnv, no Python)", kStandard,
          [](CLI::App& b, BenchEnvOptions& o) {
            b.add_option("--setting", o.setting, "NvM");
            b.add_option("--envs", o.envs, "arenas stepped together")->delimiter(',');
            b.add_option("--steps", o.steps, "decision steps of every arena");
            b.add_option("--threads", o.threads, "worker threads (0 = all cores)");
          },
          run_bench_env),
      command<BenchTrainOptions>(
          "bench", "train", "policy training/inference samples/s, dataset to optimizer step", kStandard,
          [](CLI::App& b, BenchTrainOptions& o) {
            b.add_option("--data", o.data, "dataset to draw samples from (default: a small fresh collect)");
            b.add_option("--sizes", o.sizes, "frame sizes")->delimiter(',');
            b.add_option("--steps", o.steps, "optimizer steps per size");
            b.add_option("--episodes", o.episodes, "episodes rendered per size");
            bind_key(b, "--threads", "train.threads", o.common, "torch intra-op threads (0 = all cores)");
            b.add_option("--samples", o.samples,
                         "memory, or stream: also the same steps on batches from a stream of the dataset (train.samples), "
                         "and the stream's render rate alone")
                ->check(CLI::IsMember({"memory", "stream"}));
            b.add_option("--precisions", o.precisions,
                         "training arithmetic to measure, in turn at each size (train.precision): fp32, bf16 or fp32,bf16");
          },
          run_bench_train),
      command<BenchInferOptions>(
          "bench", "infer", "a trained policy's decisions/s in fp32, bf16 and int8, and their target gaps", kStandard,
          [](CLI::App& b, BenchInferOptions& o) {
            b.add_option("--policy", o.policy, "run folder or checkpoint")->required();
            b.add_option("--data", o.data, "dataset whose frame stacks it acts on")->required();
            b.add_option("--batch", o.batch, "stacks per forward pass");
            b.add_option("--episodes", o.episodes, "episodes of the dataset used");
            bind_key(b, "--threads", "train.threads", o.common, "torch intra-op threads (0 = all cores)");
          },
          run_bench_infer),
      command<BenchServeOptions>(
          "bench", "serve", "hns guide --serve on localhost: input-to-effect latency and frame rate, 1 and 8 sessions",
          kStandard,
          [](CLI::App& b, BenchServeOptions& o) {
            b.add_option("--sessions", o.sessions, "concurrent participants, a run for each")->delimiter(',');
            b.add_option("--seconds", o.seconds, "seconds of each run");
            b.add_option("--setting", o.setting, "NvM");
          },
          run_bench_serve),
      command<ReplayCliOptions>(
          "", "replay", "render a recorded episode as an mp4 or PNG frames", kStandard | kOverwrite,
          [](CLI::App& r, ReplayCliOptions& o) {
            r.add_option("data", o.data, "hns dataset (.h5)")->required();
            r.add_option("--episode", o.episode, "episode number in file order, or use --name");
            r.add_option("--view", o.view, "god, seeker:K (its map) or hider:K (its circular view)");
            r.add_option("--video", o.video, "output .mp4");
            r.add_option("--frames", o.frames, "output folder of PNGs");
            r.add_option("--size", o.size, "god view size in pixels");
            r.add_option("--fps", o.fps, "video frames per second (one frame per 0.2 s decision step: 5 plays at real time)");
          },
          run_replay),
      command<ExportOptions>(
          "", "export", "a dataset with rendered seeker maps, or hns train's samples in robomimic's layout",
          kStandard | kOverwrite,
          [](CLI::App& x, ExportOptions& o) {
            x.add_option("data", o.data, "hns dataset (.h5)")->required();
            x.add_option("--out", o.out, "output .h5")->required();
            x.add_option("--format", o.format,
                         "hns (the dataset plus obs/seeker_map) or robomimic (data/demo_k per episode and seeker)")
                ->check(CLI::IsMember({"hns", "robomimic"}));
            x.add_option("--size", o.size, "map size in pixels (default: 156 for hns, observation.size for robomimic)");
            x.add_option("--target", o.target, "robomimic actions: long (train.horizon_long ahead) or il (train.horizon_il)")
                ->check(CLI::IsMember({"il", "long"}));
            x.add_option("--actions", o.actions,
                         "robomimic actions: normalized (metres / action_scale, in [-1, 1], robomimic's convention) or metres")
                ->check(CLI::IsMember({"normalized", "metres"}));
          },
          run_export),
      command<GradcamOptions>(
          "analyze", "gradcam", "Grad-CAM overlays on a seeker's input (ResNet-18's last block)", kStandard,
          [](CLI::App& a, GradcamOptions& o) {
            a.add_option("--policy", o.policy, "run folder or checkpoint (IL, IL-Long, PE-T)")->required();
            a.add_option("--data", o.data, "hns dataset")->required();
            a.add_option("--episode", o.episode, "episode number in file order");
            a.add_option("--seeker", o.seeker, "seeker index");
            a.add_option("--every", o.every, "decision steps between overlays");
            a.add_option("--out", o.out, "output folder of PNGs")->required();
          },
          run_gradcam),
      command<AnalyzeTargetsOptions>(
          "analyze", "targets", "predicted targets against the labels on held-out episodes", kStandard,
          [](CLI::App& a, AnalyzeTargetsOptions& o) {
            a.add_option("--policy", o.policy, "run folder or checkpoint")->required();
            a.add_option("--data", o.data, "hns dataset (its validation episodes, split as hns train does)")->required();
            a.add_flag("--all-episodes", o.all_episodes, "every episode, not only the held-out ones");
          },
          run_analyze_targets),
      command<AnalyzeGuidanceOptions>(
          "analyze", "guidance",
          "on held-out guided episodes: the policy before and after fine-tuning against the operator's moves on "
          "human-controlled steps",
          kStandard,
          [](CLI::App& a, AnalyzeGuidanceOptions& o) {
            a.add_option("--before", o.before, "the policy before fine-tuning (its stage checkpoint, or a run)")->required();
            a.add_option("--after", o.after, "the fine-tuned policy (run folder or checkpoint)")->required();
            a.add_option("--data", o.data, "guided episodes held out from fine-tuning (hns guide --seed S); a,b,... for several")
                ->required()
                ->delimiter(',');
            a.add_option("--fit", o.fit,
                         "the D_human it was fine-tuned on (a,b,...): the same measures on its training episodes, and a "
                         "linear probe from --before's frozen features to the operator's move")
                ->delimiter(',');
            a.add_option("--course", o.course, "the fine-tuned run (train.keep_epochs=true): the measures after each epoch");
          },
          [](AnalyzeGuidanceOptions& o) {
            reclaim_overrides(o.data, o.common.overrides);
            reclaim_overrides(o.fit, o.common.overrides);
            return run_analyze_guidance(o);
          }),
      command<AnalyzeTeamOptions>(
          "analyze", "team",
          "a team stage's error slot by slot on held-out episodes, against standing still, constant velocity and "
          "its own prediction from each teammate's own map",
          kStandard | kOverwrite,
          [](CLI::App& a, AnalyzeTeamOptions& o) {
            a.add_option("network", o.network,
                         "a run folder (its stages/team, else stages/mates) or a team checkpoint; its run's config.yaml "
                         "is the base config")
                ->required();
            a.add_option("--data", o.data,
                         "the run's D_heuristic, as hns train got it (a,b,...; the same order: the split is by episode)")
                ->required()
                ->delimiter(',');
            a.add_option("--out", o.out, "output .csv (one row per slot)");
          },
          [](AnalyzeTeamOptions& o) {
            reclaim_overrides(o.data, o.common.overrides);
            return run_analyze_team(o);
          }),
      command<MergeOptions>(
          "", "merge", "join the shards of collect (.h5) or eval (.json) into what one process writes", 0,
          [](CLI::App& m, MergeOptions& o) {
            m.add_option("inputs", o.inputs, "the shard files, all .h5 or all .json")->required();
            m.add_option("--out", o.out, "output .h5 or .json")->required();
            m.add_flag("--overwrite", o.overwrite,
                       "replace an existing output (it stays as it was until the new one is complete)");
          },
          run_merge),
      command<InfoOptions>(
          "", "info", "what a dataset, a run folder or a checkpoint holds", 0,
          [](CLI::App& i, InfoOptions& o) {
            i.add_option("path", o.path, "an hns dataset (.h5), a train run folder or a checkpoint (.pt)")->required();
          },
          run_info),
      command<QuantizeOptions>(
          "", "quantize", "keep eval.precision=int8's calibration in a run folder (training does it since it exists)",
          kStandard,
          [](CLI::App& q, QuantizeOptions& o) {
            q.add_option("run", o.run, "a train run folder (give the --config you evaluate it with)")->required();
          },
          run_quantize),
      command<CommonOptions>(
          "", "config", "print the resolved config as YAML", kStandard, [](CLI::App&, CommonOptions&) {}, run_config),
  };
}

// The group a command belongs to (made on first use, so help lists it in table order).
CLI::App* group_app(CLI::App& app, const std::string& group) {
  if (group.empty()) return &app;
  for (CLI::App* existing : app.get_subcommands({}))
    if (existing->get_name() == group) return existing;
  for (const auto& [name, help] : kGroups)
    if (name == group) {
      CLI::App* made = app.add_subcommand(name, help);
      made->require_subcommand(1);
      return made;
    }
  throw std::logic_error("command group '" + group + "' is not in kGroups");
}

}  // namespace

int main(int argc, char** argv) {
  hns::cli::prefer_passive_workers(argc, argv);
  CLI::App app{"hns: multi-robot hide-and-seek from single-human guidance"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hns " HNS_VERSION);
  // Hidden: parse the command line in full (flags, values, required options) and stop,
  // so the commands the documentation shows are checked without running them.
  bool parse_only = false;
  app.add_flag("--parse-only", parse_only, "parse the command line and exit")->group("");
  // Help shows each flag's default where the flag holds one itself; config-backed
  // flags name their key and default in the text.
  app.option_defaults()->always_capture_default();

  std::vector<std::pair<CLI::App*, std::function<int()>>> handlers;
  for (const Command& c : command_table()) {
    CLI::App* cmd = group_app(app, c.group)->add_subcommand(c.name, c.help);
    handlers.emplace_back(cmd, c.define(*cmd));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "hns: error: %s (see hns --help)\n", e.what());
    return 2;
  }
  if (parse_only) return 0;
  int status = 2;
  for (auto& [cmd, run] : handlers)
    if (cmd->parsed()) {
      status = run();
      break;
    }
  // An error exit skips library teardown: HDF5 would close a file whose close just
  // failed (a full disk) a second time and crash.
  if (status != 0) {
    std::fflush(nullptr);
    std::_Exit(status);
  }
  return 0;
}
