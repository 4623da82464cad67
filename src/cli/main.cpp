// hns: the single executable. Parses flags and dispatches to a subcommand.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <regex>
#include <cstdlib>

#include "commands.hpp"
#include "openmp_policy.hpp"

using namespace hns::cli;

namespace {

void add_common(CLI::App* cmd, CommonOptions& c) {
  cmd->add_option("--config", c.configs, "YAML experiment config; repeat it to compose files in order (later keys win)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--jobs", c.jobs, "worker threads (0 = all cores)");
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

}  // namespace

int main(int argc, char** argv) {
  hns::cli::prefer_passive_openmp(argc, argv);
  CLI::App app{"hns: multi-robot hide-and-seek from single-human guidance"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hns " HNS_VERSION);
  // Help shows each flag's default where the flag holds one itself; config-backed
  // flags name their key and default in the text.
  app.option_defaults()->always_capture_default();

  CollectOptions collect;
  auto* c = app.add_subcommand("collect", "collect heuristic-team episodes into an hns dataset");
  add_common(c, collect.common);
  c->add_option("--setting", collect.setting, "one setting, e.g. 3v3");
  c->add_option("--settings", collect.settings, "comma list (2v1,3v3) or 'all' (the 10 settings)");
  c->add_option("--episodes", collect.episodes, "episodes per setting (collect.episodes; eval's --episodes counts per seed)");
  c->add_option("--seed", collect.seed, "run seed");
  c->add_option("--out", collect.out, "output .h5")->required();
  c->add_flag("--resume", collect.resume, "complete an interrupted dataset");
  c->add_option("--policy", collect.policy, "heuristic, or a run folder whose policy drives every seeker (aggregation)");
  c->add_option("--team", collect.team, "k+m split when --policy names several runs");
  c->add_option("--label", collect.label, "none, or rollout: store the heuristic team's rollout from every state");
  c->add_option("--shard", collect.shard, "K/N: only the episodes of shard K of N (K in 0..N-1); hns merge joins them");

  EvalOptions eval;
  auto* e = app.add_subcommand("eval", "success rates over evaluation seeds");
  add_common(e, eval.common);
  e->add_option("--setting", eval.setting, "NvM");
  e->add_option("--seeds", eval.seeds, "number of seeds");
  e->add_option("--first-seed", eval.first_seed, "first evaluation seed");
  e->add_option("--episodes", eval.episodes, "episodes per seed (eval.episodes; collect's --episodes counts per setting)");
  e->add_option("--policy", eval.policy, "heuristic");
  e->add_option("--team", eval.team, "k+m split of a mixed team");
  e->add_option("--out", eval.out, "output .json");
  e->add_option("--device", eval.device, "cpu or cuda (learned policies)");
  e->add_option("--precision", eval.precision, "fp32 or bf16 forward passes of learned policies (eval.precision, fp32)");
  e->add_option("--operator", eval.op, "scripted or planner: guided teams (that headless operator intervenes)");
  e->add_option("--save-rollouts", eval.save_rollouts,
                 "write the evaluated episodes as an hns dataset (learned seekers: controller 2) for hns replay");
  e->add_option("--shard", eval.shard, "K/N: only the episodes of shard K of N (K in 0..N-1); hns merge joins the JSONs");
  e->add_option("--oracle", eval.oracle,
                "rollout:K: every seeker is sent where the heuristic team would be K decision steps later");

  GuideOptions guide;
  auto* gd = app.add_subcommand("guide", "record single-human guidance (D_human) in a real-time window");
  add_common(gd, guide.common);
  gd->add_option("--setting", guide.setting, "NvM");
  gd->add_option("--episodes", guide.episodes, "episodes to record, of the one setting (guide.episodes)");
  gd->add_option("--seed", guide.seed, "run seed");
  gd->add_option("--operator", guide.op, "human (the window), scripted or planner (headless)");
  gd->add_option("--policy", guide.policy, "the other seekers' policy: heuristic (default) or a run folder");
  gd->add_option("--time-scale", guide.time_scale, "window speed, 1 = real time");
  gd->add_option("--out", guide.out, "output .h5")->required();
  gd->add_flag("--resume", guide.resume, "complete an interrupted recording");
  e->add_option("--threads", eval.threads, "torch intra-op threads (0 = all cores)");

  TrainOptions train;
  auto* tr = app.add_subcommand("train", "train a method's stages (IL, IL-Long, PE-N, PE-H, PE-T, fine-tuning)");
  add_common(tr, train.common);
  tr->add_option("--method", train.method, "il, il-long, il-ft, il-long-ft, pe-n, pe-h, pe-t");
  tr->add_option("--data", train.data, "D_heuristic dataset(s)")->delimiter(',');
  tr->add_option("--human", train.human, "D_human dataset(s) (fine-tuning)")->delimiter(',');
  tr->add_option("--out", train.out, "run folder")->required();
  tr->add_option("--from", train.from, "reuse finished stages of other run folders (comma-separated, first match wins)");
  tr->add_flag("--resume", train.resume, "continue a killed run");
  tr->add_flag("--no-finetune", train.no_finetune, "a PE method's D_heuristic stages only (no --human)");
  tr->add_option("--device", train.device, "cpu or cuda");
  tr->add_option("--threads", train.threads, "torch intra-op threads (0 = all cores)");
  tr->add_option("--epochs", train.epochs, "epochs of the D_heuristic stages (train.epochs, 150)");
  tr->add_option("--finetune-epochs", train.finetune_epochs, "epochs of the fine-tuning stage (train.finetune_epochs, 50)");
  tr->add_option("--lr", train.lr, "Adam learning rate (train.lr, 0.001)");
  tr->add_option("--batch", train.batch, "global batch size; fine-tuning: per half (train.batch, 128)");
  tr->add_option("--world-size", train.world_size, "processes of a distributed run (default: $WORLD_SIZE, else 1)");
  tr->add_option("--rank", train.rank, "this process's rank, 0 writes the run folder (default: $RANK, else 0)");
  tr->add_option("--master", train.master,
                 "HOST:PORT of rank 0's rendezvous (default: $MASTER_ADDR:$MASTER_PORT, else 127.0.0.1:29500)");
  tr->add_option("--dist-timeout", train.dist_timeout,
                 "seconds a rank waits for the others (rendezvous and every collective; default 120)");

  auto* bench = app.add_subcommand("bench", "benchmarks that print their figures");
  bench->require_subcommand(1);
  BenchSimOptions bench_sim;
  auto* bs = bench->add_subcommand("sim", "physics steps/s and real-time factor on one core");
  add_common(bs, bench_sim.common);
  bs->add_option("--setting", bench_sim.setting, "NvM");
  bs->add_option("--episodes", bench_sim.episodes, "episodes to run");
  bs->add_option("--seed", bench_sim.seed, "bench seed");

  BenchRenderOptions bench_render;
  auto* br = bench->add_subcommand("render", "seeker observations/s on one core, sim vs render time");
  add_common(br, bench_render.common);
  br->add_option("--setting", bench_render.setting, "NvM");
  br->add_option("--episodes", bench_render.episodes, "episodes to run");
  br->add_option("--size", bench_render.size, "map size in pixels");

  BenchEnvOptions bench_env;
  auto* be = bench->add_subcommand("env", "environment agent steps/s of n arenas on C++ threads (Python's VecEnv, no Python)");
  add_common(be, bench_env.common);
  be->add_option("--setting", bench_env.setting, "NvM");
  be->add_option("--envs", bench_env.envs, "arenas stepped together")->delimiter(',');
  be->add_option("--steps", bench_env.steps, "decision steps of every arena");
  be->add_option("--threads", bench_env.threads, "worker threads (0 = all cores)");

  ReplayCliOptions replay;
  auto* rp = app.add_subcommand("replay", "render a recorded episode as an mp4 or PNG frames");
  add_common(rp, replay.common);
  rp->add_option("data", replay.data, "hns dataset (.h5)")->required();
  rp->add_option("--episode", replay.episode, "episode number in file order, or use --name");
  rp->add_option("--view", replay.view, "god, seeker:K (its map) or hider:K (its circular view)");
  rp->add_option("--video", replay.video, "output .mp4");
  rp->add_option("--frames", replay.frames, "output folder of PNGs");
  rp->add_option("--size", replay.size, "god view size in pixels");
  rp->add_option("--fps", replay.fps, "video frames per second (one frame per 0.2 s decision step: 5 plays at real time)");

  ExportOptions exp;
  auto* ex = app.add_subcommand("export", "a dataset with rendered seeker maps, or hns train's samples in robomimic's layout");
  add_common(ex, exp.common);
  ex->add_option("data", exp.data, "hns dataset (.h5)")->required();
  ex->add_option("--out", exp.out, "output .h5")->required();
  ex->add_option("--format", exp.format, "hns (the dataset plus obs/seeker_map) or robomimic (data/demo_k per episode and seeker)")
      ->check(CLI::IsMember({"hns", "robomimic"}));
  ex->add_option("--size", exp.size, "map size in pixels (default: 156 for hns, observation.size for robomimic)");
  ex->add_option("--target", exp.target, "robomimic actions: long (train.horizon_long ahead) or il (train.horizon_il)")
      ->check(CLI::IsMember({"il", "long"}));
  ex->add_option("--actions", exp.actions,
                 "robomimic actions: normalized (metres / action_scale, in [-1, 1], robomimic's convention) or metres")
      ->check(CLI::IsMember({"normalized", "metres"}));

  BenchTrainOptions bench_train;
  auto* bt = bench->add_subcommand("train", "policy training/inference samples/s, dataset to optimizer step");
  add_common(bt, bench_train.common);
  bt->add_option("--data", bench_train.data, "dataset to draw samples from (default: a small fresh collect)");
  bt->add_option("--sizes", bench_train.sizes, "frame sizes")->delimiter(',');
  bt->add_option("--steps", bench_train.steps, "optimizer steps per size");
  bt->add_option("--episodes", bench_train.episodes, "episodes rendered per size");
  bt->add_option("--threads", bench_train.threads, "torch intra-op threads (0 = all cores)");

  BenchInferOptions bench_infer;
  auto* bi = bench->add_subcommand("infer", "a trained policy's decisions/s in fp32 and bf16, and their target gap");
  add_common(bi, bench_infer.common);
  bi->add_option("--policy", bench_infer.policy, "run folder or checkpoint")->required();
  bi->add_option("--data", bench_infer.data, "dataset whose frame stacks it acts on")->required();
  bi->add_option("--batch", bench_infer.batch, "stacks per forward pass");
  bi->add_option("--episodes", bench_infer.episodes, "episodes of the dataset used");
  bi->add_option("--threads", bench_infer.threads, "torch intra-op threads (0 = all cores)");

  auto* analyze = app.add_subcommand("analyze", "the paper's analyses");
  analyze->require_subcommand(1);
  GradcamOptions gradcam;
  auto* gc = analyze->add_subcommand("gradcam", "Grad-CAM overlays on a seeker's input (ResNet-18's last block)");
  add_common(gc, gradcam.common);
  gc->add_option("--policy", gradcam.policy, "run folder or checkpoint (IL, IL-Long, PE-T)")->required();
  gc->add_option("--data", gradcam.data, "hns dataset")->required();
  gc->add_option("--episode", gradcam.episode, "episode number in file order");
  gc->add_option("--seeker", gradcam.seeker, "seeker index");
  gc->add_option("--every", gradcam.every, "decision steps between overlays");
  gc->add_option("--out", gradcam.out, "output folder of PNGs")->required();

  AnalyzeTargetsOptions targets;
  auto* at = analyze->add_subcommand("targets", "predicted targets against the labels on held-out episodes");
  add_common(at, targets.common);
  at->add_option("--policy", targets.policy, "run folder or checkpoint")->required();
  at->add_option("--data", targets.data, "hns dataset (its validation episodes, split as hns train does)")->required();
  at->add_flag("--all-episodes", targets.all_episodes, "every episode, not only the held-out ones");

  AnalyzeGuidanceOptions guidance;
  auto* ag = analyze->add_subcommand("guidance", "on held-out guided episodes: the policy before and after fine-tuning "
                                                 "against the operator's moves on human-controlled steps");
  add_common(ag, guidance.common);
  ag->add_option("--before", guidance.before, "the policy before fine-tuning (its stage checkpoint, or a run)")->required();
  ag->add_option("--after", guidance.after, "the fine-tuned policy (run folder or checkpoint)")->required();
  ag->add_option("--data", guidance.data, "guided episodes held out from fine-tuning (hns guide --seed S); a,b,... for several")
      ->required()
      ->delimiter(',');

  MergeOptions merge;
  auto* mg = app.add_subcommand("merge", "join the shards of collect (.h5) or eval (.json) into what one process writes");
  mg->add_option("inputs", merge.inputs, "the shard files, all .h5 or all .json")->required();
  mg->add_option("--out", merge.out, "output .h5 or .json")->required();
  mg->add_flag("--overwrite", merge.overwrite, "replace an existing output (it stays as it was until the new one is complete)");

  InfoOptions info;
  auto* in = app.add_subcommand("info", "what a dataset, a run folder or a checkpoint holds");
  in->add_option("path", info.path, "an hns dataset (.h5), a train run folder or a checkpoint (.pt)")->required();

  CommonOptions config;
  auto* cf = app.add_subcommand("config", "print the resolved config as YAML");
  add_common(cf, config);

  for (auto [cmd, common] : std::initializer_list<std::pair<CLI::App*, CommonOptions*>>{
           {c, &collect.common}, {e, &eval.common}, {bs, &bench_sim.common}, {br, &bench_render.common}, {be, &bench_env.common},
           {rp, &replay.common}, {ex, &exp.common}, {cf, &config}, {tr, &train.common},
           {bt, &bench_train.common}, {bi, &bench_infer.common}, {gd, &guide.common}, {gc, &gradcam.common},
           {at, &targets.common}})
    add_overrides(cmd, *common);
  for (auto [cmd, common] : std::initializer_list<std::pair<CLI::App*, CommonOptions*>>{
           {c, &collect.common}, {e, &eval.common}, {rp, &replay.common}, {ex, &exp.common}, {gd, &guide.common}})
    add_overwrite(cmd, *common);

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
  auto dispatch = [&]() -> int {
    if (c->parsed()) return run_collect(collect);
    if (e->parsed()) return run_eval(eval);
    if (bs->parsed()) return run_bench_sim(bench_sim);
    if (cf->parsed()) return run_config(config);
    if (br->parsed()) return run_bench_render(bench_render);
    if (be->parsed()) return run_bench_env(bench_env);
    if (tr->parsed()) return run_train(train);
    if (gd->parsed()) return run_guide(guide);
    if (gc->parsed()) return run_gradcam(gradcam);
    if (at->parsed()) return run_analyze_targets(targets);
    if (ag->parsed()) return run_analyze_guidance(guidance);
    if (bt->parsed()) return run_bench_train(bench_train);
    if (bi->parsed()) return run_bench_infer(bench_infer);
    if (rp->parsed()) return run_replay(replay);
    if (ex->parsed()) return run_export(exp);
    if (mg->parsed()) return run_merge(merge);
    if (in->parsed()) return run_info(info);
    return 2;
  };
  reclaim_overrides(train.data, train.common.overrides);
  reclaim_overrides(train.human, train.common.overrides);
  const int status = dispatch();
  // An error exit skips library teardown: HDF5 would close a file whose close just
  // failed (a full disk) a second time and crash.
  if (status != 0) {
    std::fflush(nullptr);
    std::_Exit(status);
  }
  return 0;
}
