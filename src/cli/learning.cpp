// The commands and helpers that need LibTorch (built with HNS_WITH_TORCH; without
// it, no_learning.cpp stands in): train, bench train and infer, the analyses, the
// robomimic export, and what the other commands ask of the learning module.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>

#include "hns/eval/collect.hpp"
#include "hns/learn/analyze.hpp"
#include "hns/learn/analyze_team.hpp"
#include "hns/learn/bench.hpp"
#include "hns/learn/precision.hpp"
#include "hns/learn/export.hpp"
#include "hns/learn/gradcam.hpp"
#include "hns/learn/policy.hpp"
#include "hns/learn/train.hpp"
#include "hns/util/parallel.hpp"
#include "hns/util/text.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace hns::cli {

bool has_learning() { return true; }

PolicyLoader policy_loader(const Config& cfg) { return learned_policy_loader(cfg); }

std::optional<std::string> learning_error(const std::exception& e) {
  if (const auto* train_error = dynamic_cast<const TrainError*>(&e)) return std::string(train_error->what());
  return std::nullopt;
}

std::vector<std::string> method_stage_order(Method method) { return method_stages(method, true); }

std::optional<std::string> checkpoint_header(const std::string& path) { return checkpoint_summary(path); }

// hns train's samples of one dataset in robomimic's layout (needs the learning module).
int export_robomimic_file(const std::string& data, const std::string& out, const Config& cfg, const ExportOptions& o) {
  const RobomimicSummary r = export_robomimic({data}, out, cfg, {o.target, o.actions == "metres"});
  std::cout << "export: " << r.demos << " demos (" << r.train << " train, " << r.valid << " valid), " << r.samples
            << " samples of " << cfg.observation.frames << " frames of " << cfg.observation.size << " x "
            << cfg.observation.size << ", actions = metres / " << r.action_scale << " (" << r.clipped
            << " values clipped) -> " << out << "\n";
  return 0;
}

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
    if (colon == std::string::npos || colon == 0)
      throw std::invalid_argument("--master '" + *o.master + "': give HOST:PORT");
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

int run_train(const TrainOptions& o) {
  return guarded([&]() -> int {
    TrainRequest request;
    request.cfg = resolve_run(o.common);
    request.overrides = command_overrides(o.common);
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
    check_distinct_inputs(inputs, "--data/--human",
                          "given twice, its episodes would be both trained on and validated on");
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
    if (writer) {
      // int8's calibration kept in the run: evaluation then reads only the run.
      const auto kept = write_int8_calibrations(o.out, request.cfg);
      if (!kept.empty()) std::cout << "train: int8 calibration of " << kept.size() << " checkpoints kept in " << o.out << "\n";
      std::cout << "train: " << choice_name(request.cfg.train.method) << " -> " << policy << "\n";
    }
    return 0;
  });
}

int run_quantize(const QuantizeOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common);
    if (!fs::is_directory(o.run)) return fail(o.run + ": no such run folder");
    OutputLock lock(o.run);
    const auto kept = write_int8_calibrations(o.run, cfg);
    if (kept.empty()) return fail(o.run + ": no checkpoint that acts (or a build without oneDNN)");
    for (const auto& file : kept) std::cout << "quantize: " << file << "\n";
    return 0;
  });
}

namespace {

// One size's figures in one arithmetic: fp32's keys as before the option, bf16's
// the same keys with a bf16_ prefix.
void print_bench_train(const TrainBenchResult& r, TrainPrecision precision, const std::string& samples) {
  const std::string key = precision == TrainPrecision::Fp32 ? "" : choice_name(precision) + "_";
  const long size = r.size;
  std::printf(
      "size %ld, %s: %ld samples drawn at %.0f/s; train %.1f samples/s (network + batching), %.1f "
      "(network alone, prepared batches); inference %.1f samples/s\n",
      size, choice_name(precision).c_str(), r.samples, r.render_per_s(), r.train_per_s(), r.network_per_s(), r.infer_per_s());
  const char* k = key.c_str();
  std::printf(
      "%strain_samples_per_s_%ld=%.2f\n%snetwork_train_samples_per_s_%ld=%.2f\n"
      "%send_to_end_train_samples_per_s_%ld=%.2f\n%sinfer_samples_per_s_%ld=%.2f\n",
      k, size, r.train_per_s(), k, size, r.network_per_s(), k, size, r.end_to_end_per_s(), k, size, r.infer_per_s());
  // The end-to-end pass's profile: its warm steps' rate (batch assembly included),
  // what batch assembly takes of a warm step, and the first two steps' extra time.
  std::printf("%swarm_train_samples_per_s_%ld=%.2f\n%swarm_fill_share_%ld=%.4f\n%scold_start_extra_s_%ld=%.3f\n", k,
              size, r.warm_per_s(), k, size, r.warm_fill_seconds() / r.warm_step_seconds(), k, size,
              r.cold_extra_seconds());
  if (samples == "stream")
    std::printf(
        "%sstream_train_samples_per_s_%ld=%.2f\n%sstream_vs_memory_train_%ld=%.3f\n%sstream_render_samples_per_s_%ld=%."
        "2f\n",
        k, size, r.stream_train_per_s(), k, size, r.stream_train_per_s() / r.train_per_s(), k, size,
        r.stream_render_per_s());
}

}  // namespace

int run_bench_train(const BenchTrainOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common);
    // Checked before a dataset is collected: a bad list costs nothing.
    std::vector<TrainPrecision> precisions;
    for (const std::string& p : split_list(o.precisions)) {
      const auto precision = parse_choice<TrainPrecision>(p);
      if (!precision || *precision == TrainPrecision::Auto) return fail("--precisions: '" + p + "' is not fp32 or bf16");
      precisions.push_back(*precision);
    }
    if (precisions.empty()) return fail("--precisions: give fp32, bf16 or fp32,bf16");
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
    std::printf("bench train: ResNet-18 (20-channel input), batch %d, %d threads, IL-Long target; this CPU %s bf16 "
                "hardware\n",
                cfg.train.batch, threads, cpu_has_bf16() ? "has" : "has no");
    if (const std::string warning = bf16_emulation_warning(TrainPrecision::Bf16);
        !warning.empty() && std::count(precisions.begin(), precisions.end(), TrainPrecision::Bf16))
      std::fprintf(stderr, "hns: warning: %s\n", warning.c_str());
    for (long size : o.sizes) {
      std::map<TrainPrecision, TrainBenchResult> by_precision;
      for (const TrainPrecision precision : precisions)
        by_precision[precision] = bench_train(cfg, data, static_cast<int>(size), static_cast<int>(o.steps),
                                              static_cast<int>(o.episodes), o.samples == "stream", precision == TrainPrecision::Bf16);
      for (const TrainPrecision precision : precisions) print_bench_train(by_precision[precision], precision, o.samples);
      if (by_precision.count(TrainPrecision::Fp32) && by_precision.count(TrainPrecision::Bf16)) {
        const TrainBenchResult &fp32 = by_precision[TrainPrecision::Fp32], &bf16 = by_precision[TrainPrecision::Bf16];
        std::printf("bf16_speedup_end_to_end_%ld=%.3f\nbf16_speedup_network_%ld=%.3f\nbf16_speedup_infer_%ld=%.3f\n", size,
                    bf16.end_to_end_per_s() / fp32.end_to_end_per_s(), size,
                    bf16.network_per_s() / fp32.network_per_s(), size, bf16.infer_per_s() / fp32.infer_per_s());
      }
    }
    if (!o.data) fs::remove(data);
    return 0;
  });
}

int run_bench_infer(const BenchInferOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common);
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
    if (r.int8)
      std::printf("int8_per_s=%.1f\nint8_speedup=%.2f\nint8_target_gap_mean_m=%.4f\nint8_target_gap_max_m=%.4f\n",
                  r.int8_per_s, r.int8_per_s / r.fp32_per_s, r.int8_mean_gap_m, r.int8_max_gap_m);
    else
      std::printf("int8: not in this build (libdnnl-dev)\n");
    return 0;
  });
}

int run_gradcam(const GradcamOptions& o) {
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
    GradcamRequest r{
        o.policy, o.data, static_cast<int>(o.episode), static_cast<int>(o.seeker), o.out, static_cast<int>(o.every)};
    // Marked first: a run stopped part-way (a full disk) leaves a folder a rerun may write into.
    write_file_atomically(o.out + "/" + kGradcamMarker, "overlays written by hns analyze gradcam\n");
    const int n = gradcam(r, cfg);
    fresh_folder.done = true;
    std::cout << "gradcam: " << n << " overlays -> " << o.out << "\n";
    return 0;
  });
}

int run_analyze_targets(const AnalyzeTargetsOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common);
    const TargetReport r = analyze_targets(o.policy, o.data, cfg, o.all_episodes);
    std::printf("targets: %ld samples of %d %s episodes\n", r.samples, r.episodes, o.all_episodes ? "" : "held-out");
    std::printf(
        "error_m=%.3f mse_per_coordinate=%.3f cos_true=%.3f within_90deg=%.3f cos_past=%.3f "
        "label_cos_past=%.3f\n",
        r.error_m, r.mse_per_coordinate, r.cos_true, r.within_90deg, r.cos_past, r.cos_true_past);
    return 0;
  });
}

int run_analyze_guidance(const AnalyzeGuidanceOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = resolve(o.common);
    const GuidanceReport r = analyze_guidance({o.before, o.after, o.data, o.fit, o.course}, cfg);
    std::printf("guidance: %ld human-controlled seeker-steps (of %ld) in %d episodes\n", r.human_samples, r.steps,
                r.episodes);
    // error_m is against the guided steps' own label, which train.human_target chooses: where the
    // seeker went (future) or the clicked waypoint itself (waypoint); the line says which.
    std::printf("labels: human_target=%s within_45deg_of_operator=%.3f\n", choice_name(cfg.train.human_target).c_str(),
                r.label_within_45deg);
    auto side_line = [](const std::string& name, const GuidanceSide& side) {
      std::printf("%s: error_m=%.3f within_45deg_of_operator=%.3f cos_operator=%.3f\n", name.c_str(), side.error_m,
                  side.within_45deg, side.cos_operator);
    };
    side_line("before", r.before);
    side_line("after", r.after);
    // The same steps before and after: a paired change, its interval clustered by episode.
    std::printf("after_minus_before: within_45deg=%+.3f ci95=%.3f error_m=%+.3f ci95=%.3f clusters=%d resolved=%s\n",
                r.agreement_change.mean, r.agreement_change.ci95, r.error_change.mean, r.error_change.ci95,
                r.agreement_change.clusters,
                std::abs(r.agreement_change.mean) > r.agreement_change.ci95 ? "yes" : "no");
    if (r.fit_samples == 0) return 0;
    // The fine-tuning set itself: does the head fit what it was trained on?
    std::printf("fit: %ld human-controlled seeker-steps of the fine-tuning episodes\n", r.fit_samples);
    side_line("fit_before", r.fit_before);
    side_line("fit_after", r.fit_after);
    std::printf("probe: features=%d fit_within_45deg=%.3f held_out_within_45deg=%.3f\n", r.probe.features,
                r.probe.fit_within_45deg, r.probe.held_out_within_45deg);
    for (const GuidanceEpoch& e : r.course)
      std::printf("epoch %d: fit_error_m=%.3f fit_within_45deg=%.3f held_out_error_m=%.3f held_out_within_45deg=%.3f\n",
                  e.epoch, e.fit.error_m, e.fit.within_45deg, e.held_out.error_m, e.held_out.within_45deg);
    return 0;
  });
}

namespace {

// "1.23" or "-" for a measure without samples.
std::string metres(double v) {
  if (!std::isfinite(v)) return "-";
  char text[16];
  std::snprintf(text, sizeof text, "%.2f", v);
  return text;
}

// One readable line per slot: the network beside the baselines and the bound.
void print_team_report(const TeamReport& r, const TrainConfig& t) {
  std::printf("team: %s (stage %s), %ld held-out samples of %d episode%s; errors in %s (train.targets=%s, "
              "team_frame=%s)\n",
              r.checkpoint.c_str(), r.stage.c_str(), r.samples, r.episodes, r.episodes == 1 ? "" : "s",
              t.targets == Targets::Direction ? "unit vectors" : "m", choice_name(t.targets).c_str(),
              choice_name(t.team_frame).c_str());
  for (size_t k = 0; k < r.slots.size(); ++k) {
    const TeamSlot& s = r.slots[k];
    std::printf("  %-10s %6ld samples  network %5s  standing still %5s  constant velocity %5s", team_slot_name(k),
                s.samples, metres(s.network).c_str(), metres(s.standing_still).c_str(),
                metres(s.constant_velocity).c_str());
    // The bound and the network on the same matched samples (a subset of the slot's).
    if (k > 0 && s.bound_samples > 0)
      std::printf("  own map %5s (network %s on those %ld)", metres(s.own_map_bound).c_str(),
                  metres(s.network_on_bound).c_str(), s.bound_samples);
    else if (k > 0)
      std::printf("  own map     - (no matched sample)");
    std::printf("\n");
  }
}

}  // namespace

int run_analyze_team(const AnalyzeTeamOptions& o) {
  return guarded([&]() -> int {
    const Config cfg = run_folder_config(o.network, o.common);
    // The output is checked (and locked) before any work.
    std::optional<OutputLock> lock;
    if (o.out) {
      std::vector<std::string> inputs = spec_inputs(o.common, o.network);
      inputs.insert(inputs.end(), o.data.begin(), o.data.end());
      inputs.push_back(o.network);
      check_file_output(*o.out, inputs, o.common.overwrite);
      check_writable(*o.out);
      lock.emplace(*o.out);
    }
    const TeamReport r = analyze_team(o.network, o.data, cfg);
    print_team_report(r, cfg.train);
    if (o.out) write_file_atomically(*o.out, team_report_csv(r));
    return 0;
  });
}

}  // namespace hns::cli
