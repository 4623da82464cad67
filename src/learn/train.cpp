#include "hns/learn/train.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <thread>

#include "checkpoint.hpp"
#include "distributed.hpp"
#include "hns/config/compare.hpp"
#include "loss.hpp"
#include "forward.hpp"
#include "methods.hpp"
#include "net_modes.hpp"
#include "autocast.hpp"
#include "run_folder.hpp"
#include "stage_reuse.hpp"
#include "stream.hpp"
#include "hns/learn/model.hpp"
#include "hns/learn/samples.hpp"
#include "hns/sim/rng.hpp"
#include "hns/util/files.hpp"
#include "hns/util/progress.hpp"

namespace fs = std::filesystem;

namespace hns {

namespace {

struct Context {
  const TrainRequest& request;
  const Config& cfg;
  const MethodDef& method;
  torch::Device device;
  RunFolder run;
  SampleSet heuristic, human;
  Split heuristic_split;
  std::map<StageId, PolicyNet> finished;  // each finished stage's best network
  StageId last_stage = StageId::IlLong;   // the stage finished most recently
  ProcessGroup* group = nullptr;              // distributed runs only
  // train.samples = stream: D_heuristic's training and validation episodes, streamed
  // (c.heuristic stays empty).
  std::unique_ptr<SampleStream> stream_train, stream_val;
  // Channels-last weights and inputs on the CPU (see to_channels_last), in one
  // process and on every rank alike (the collectives copy through contiguous
  // buffers, by logical index).
  bool channels_last() const { return device.is_cpu(); }
  int rank() const { return group ? group->rank() : 0; }
  int world() const { return group ? group->size() : 1; }
  int channels() const { return cfg.observation.frames * 4; }
  // train.precision as resolved for this run (auto: by this CPU; kept on resume).
  bool bf16 = false;
};

CheckpointMeta meta_for(const Context& c, const StageDef& s) {
  CheckpointMeta m;
  m.method = choice_name(c.cfg.train.method);
  m.stage = s.name;
  m.kind = s.kind;
  m.outputs = s.outputs;
  m.frames = c.cfg.observation.frames;
  m.size = c.cfg.observation.size;
  m.channels = c.channels();
  m.frame_spacing = c.cfg.observation.frame_spacing;
  m.targets = c.cfg.train.targets;
  m.direction_step = c.cfg.train.direction_step;
  return m;
}

// This rank's part of a global batch; a distributed run skips (on every rank
// alike) a last batch smaller than the group.
std::optional<std::vector<size_t>> local_batch(const std::vector<size_t>& batch, ProcessGroup* group) {
  if (!group) return batch;
  if (batch.size() < static_cast<size_t>(group->size())) return std::nullopt;
  return rank_slice(batch, group->rank(), group->size());
}

// Whether a stage trains more than the acting head on cached features: a full stage,
// or fine-tuning with part of the encoder or network A's head (train.finetune_team).
bool trains_encoder(const TrainConfig& t, const StageDef& s) {
  return s.mode == Mode::Full ||
         (s.mode == Mode::FineTune && (t.finetune_encoder != FinetuneEncoder::None || t.finetune_team));
}

// Builds a stage's network from the stages before it.
PolicyNet initial_net(Context& c, const StageDef& s) {
  torch::manual_seed(static_cast<uint64_t>(c.cfg.train.seed) + std::hash<std::string>{}(s.name) % 1000);
  PolicyNet net(s.kind, c.channels(), s.outputs);
  auto need = [&](StageId id) -> PolicyNet& {
    auto it = c.finished.find(id);
    if (it == c.finished.end()) throw TrainError("stage '" + s.name + "' needs stage '" + stage_name(id) + "' first");
    return it->second;
  };
  if (s.id == StageId::PeTHead) {
    copy_parameters(*net->encoder, *need(StageId::Team)->encoder);
    if (net->kind == NetKind::PeN) use_team_as_network_a(*net, *need(StageId::Team));
    if (s.mode == Mode::Head) net->freeze_encoders();
  } else if (s.id == StageId::PeN) {
    copy_parameters(*net->mates_encoder, *need(StageId::Mates)->encoder);
    copy_parameters(*net->mates_head, *need(StageId::Mates)->head);
    for (auto& p : net->mates_encoder->parameters()) p.set_requires_grad(false);
    for (auto& p : net->mates_head->parameters()) p.set_requires_grad(false);
  } else if (s.id == StageId::PeHHead) {
    copy_parameters(*net->encoder, *need(StageId::IlLong)->encoder);
    copy_parameters(*net->mates_encoder, *need(StageId::Mates)->encoder);
    if (s.mode == Mode::Head) net->freeze_encoders();
  } else if (s.id == StageId::FineTune) {
    // The stage before it in the method's order, its encoders frozen but for what
    // train.finetune_encoder trains.
    copy_parameters(*net, *need(c.last_stage));
    net->freeze_encoders();
    unfreeze_for_finetune(*net->encoder, c.cfg.train.finetune_encoder);
    // train.finetune_team: network A's head (the team head's teammate rows) trains too.
    if (c.cfg.train.finetune_team)
      for (auto& p : net->mates_head->parameters()) p.set_requires_grad(true);
  }
  net->to(c.device);
  return net;
}

// How a stage starts, as the writer found its folder (broadcast to every rank).
enum class StageStart : int64_t { Train = 0, Done = 1 };

// The writer's view of a stage before any work: finished here or elsewhere (the
// network is ready), or to train from `start_epoch`. Copies a --from stage in.
StageStart stage_start(Context& c, const StageDef& s, PolicyNet& ready) {
  const std::string dir = c.run.stage_dir(s.name), best = dir + "/best.pt";
  fs::create_directories(dir);
  // A finished stage of this run or of --from is reused as it is.
  if (fs::exists(dir + "/done")) {
    ready = load_checkpoint(best);
    return StageStart::Done;
  }
  if (const auto reusable = finished_elsewhere(c.request, s.id)) {
    const std::string source = *reusable + "/best.pt";
    const CheckpointMeta reused = read_checkpoint_meta(source);
    check_input_spec(reused, c.cfg.observation, source);
    if (reused.targets != c.cfg.train.targets)
      throw TrainError(source + ": trained on " + choice_name(reused.targets) +
                       " targets, but the config gives train.targets=" + choice_name(c.cfg.train.targets));
    copy_file_atomically(source, best);
    write_file_atomically(dir + "/inputs.txt", stage_inputs(c.request, s.id));
    write_file_atomically(dir + "/done", "from " + source + "\n");
    c.run.log("stage " + s.name + ": reused from " + source);
    ready = load_checkpoint(best);
    return StageStart::Done;
  }
  return StageStart::Train;
}

// Every rank learns how the writer starts the stage; a finished network is
// broadcast into `ready` on the other ranks.
StageStart agree_stage_start(Context& c, const StageDef& s, PolicyNet& ready) {
  StageStart start = c.run.writer() ? stage_start(c, s, ready) : StageStart::Train;
  if (!c.group) return start;
  torch::Tensor code = torch::tensor({static_cast<int64_t>(start)}, torch::kInt64);
  c.group->broadcast(code);
  start = static_cast<StageStart>(code[0].item<int64_t>());
  if (start == StageStart::Done) {
    if (!c.run.writer()) {
      ready = PolicyNet(s.kind, c.channels(), s.outputs);
      ready->to(c.device);
    }
    broadcast_module(*c.group, *ready);
  }
  return start;
}

// The gradients of `params` (and one loss value) summed over the ranks, in one
// all-reduce; returns the summed loss.
double allreduce_gradients(ProcessGroup& group, const std::vector<torch::Tensor>& params, const torch::Tensor& loss) {
  std::vector<torch::Tensor> parts;
  for (const auto& p : params) parts.push_back(p.grad().defined() ? p.grad().flatten() : torch::zeros({p.numel()}, p.options()));
  parts.push_back(loss.detach().reshape({1}).to(params.front().dtype()));
  torch::Tensor flat = torch::cat(parts);
  group.allreduce_sum(flat);
  int64_t offset = 0;
  for (const auto& p : params) {
    torch::Tensor summed = flat.slice(0, offset, offset + p.numel()).view_as(p);
    if (p.grad().defined()) p.mutable_grad().copy_(summed);
    else p.mutable_grad() = summed.clone();
    offset += p.numel();
  }
  return flat[offset].item<double>();
}

// A fine-tuning loss from its two halves: the human-controlled one weighted by
// train.human_share, the heuristic-controlled one by the rest.
template <class Loss>
Loss weigh_halves(const TrainConfig& t, const Loss& human, const Loss& heuristic) {
  return t.human_share * human + (1.0 - t.human_share) * heuristic;
}

// A step's loss: the mean squared error of the batch (fine-tuning: its human half
// weighted by train.human_share, its heuristic half by the rest). In a distributed run `mine` is this rank's slice and the counts
// are the global batch's, so summing the ranks' gradients gives the gradient of
// the global mean.
torch::Tensor step_loss(Context& c, Forward& forward, const SampleSet& set, const StageDef& s,
                        const std::vector<size_t>& mine, const std::vector<size_t>* mine_other) {
  const bool mask = c.cfg.train.mask_padding;
  // train.finetune_team: each half's error on its own target and, from the same pass,
  // network A's teammate rows against the teammates' moves.
  const bool mates_too = s.mode == Mode::FineTune && c.cfg.train.finetune_team;
  std::vector<SquaredError> parts;  // the first half's errors, then the other half's
  const auto add_half = [&](const std::vector<size_t>& idx, double own_weight) {
    if (!mates_too) return parts.push_back(squared_error(forward(idx), set, idx, s.target, mask, own_weight));
    const auto [own, mates] = forward.own_and_mates(idx);
    parts.push_back(squared_error(own, set, idx, s.target, mask));
    parts.push_back(squared_error(mates, set, idx, Target::Mates, mask));
  };
  add_half(mine, c.cfg.train.team_own_weight);
  if (mine_other) add_half(*mine_other, 1.0);
  std::vector<double> counts;
  for (const auto& p : parts) counts.push_back(p.count);
  if (c.group) {
    torch::Tensor all = torch::tensor(counts, torch::kFloat64);
    c.group->allreduce_sum(all);
    for (size_t k = 0; k < counts.size(); ++k) counts[k] = all[k].item<double>();
  }
  const size_t per_half = mates_too ? 2 : 1;
  const auto half_loss = [&](size_t first) {
    torch::Tensor loss = parts[first].sum / std::max(1.0, counts[first]);
    for (size_t k = first + 1; k < first + per_half; ++k) loss = loss + parts[k].sum / std::max(1.0, counts[k]);
    return loss;
  };
  torch::Tensor loss = half_loss(0);
  if (mine_other) loss = weigh_halves(c.cfg.train, loss, half_loss(per_half));
  return loss;
}

// A stage's sample pools. Fine-tuning draws balanced batches of human-controlled
// (a) and heuristic-controlled (b) samples of D_human; the other stages use (a) of
// D_heuristic alone.
struct StagePools {
  std::vector<size_t> train_a, train_b, val_a, val_b, train_pool;
};
StagePools stage_pools(const Context& c, const StageDef& s, const SampleSet& set) {
  StagePools p;
  if (s.mode != Mode::FineTune) {
    p.train_a = c.heuristic_split.train;
    p.val_a = c.heuristic_split.val;
    return p;
  }
  const Split split = split_by_episode(set.episode, c.cfg.train.val_fraction, c.cfg.train.seed);
  p.train_pool = split.train;
  for (size_t i : split.train) (set.human[i] ? p.train_a : p.train_b).push_back(i);
  for (size_t i : split.val) (set.human[i] ? p.val_a : p.val_b).push_back(i);
  if (p.train_a.empty()) throw TrainError("stage ft: D_human has no human-controlled samples");
  if (p.train_b.empty()) p.train_b = p.train_a;
  return p;
}

// Where a stage's training stands: its optimiser, the next epoch, the best
// validation loss so far.
struct StageProgress {
  std::vector<torch::Tensor> params;
  torch::optim::Adam optimizer;
  int start_epoch = 0;
  double best_val = std::numeric_limits<double>::infinity();
};

// A stage's learning rate: fine-tuning's own where train.finetune_lr is set.
double stage_lr(const TrainConfig& t, const StageDef& s) {
  return s.mode == Mode::FineTune && t.finetune_lr > 0 ? t.finetune_lr : t.lr;
}

// The trained parameters and their optimiser, resumed from the stage's last
// checkpoint when there is one; every rank starts from the writer's state.
StageProgress resume_stage(Context& c, const StageDef& s, PolicyNet& net) {
  const std::string dir = c.run.stage_dir(s.name);
  const std::string best = dir + "/best.pt", last = dir + "/last.pt", optim_path = dir + "/last_optim.pt";
  std::vector<torch::Tensor> params;
  for (auto& p : (trains_encoder(c.cfg.train, s) ? net->parameters() : net->head_parameters()))
    if (p.requires_grad()) params.push_back(p);
  StageProgress st{params, torch::optim::Adam(params, torch::optim::AdamOptions(stage_lr(c.cfg.train, s)))};
  if (c.run.writer() && c.request.resume && fs::exists(last) && fs::exists(optim_path)) {
    CheckpointMeta saved;
    PolicyNet resumed = load_checkpoint(last, &saved);
    copy_parameters(*net, *resumed);
    torch::load(st.optimizer, optim_path);
    st.start_epoch = saved.epoch + 1;
    st.best_val = fs::exists(best) ? read_checkpoint_meta(best).best_val : st.best_val;
    c.run.log("stage " + s.name + ": resumed after epoch " + std::to_string(saved.epoch));
  }
  if (c.group) {
    broadcast_module(*c.group, *net);
    broadcast_adam_state(*c.group, st.optimizer, st.params);
    torch::Tensor epoch0 = torch::tensor({static_cast<int64_t>(st.start_epoch)}, torch::kInt64);
    c.group->broadcast(epoch0);
    st.start_epoch = static_cast<int>(epoch0[0].item<int64_t>());
  }
  return st;
}

// What one epoch of steps did.
struct EpochSteps {
  double loss_sum = 0;  // loss x samples, over the (human) batches
  long seen = 0;        // samples stepped on, both halves of a fine-tuning batch
  long steps = 0;
};

// One optimiser step on this rank's part of a batch (and, fine-tuning, its other
// half); returns the batch's loss, summed over ranks.
double optimiser_step(Context& c, const StageDef& s, Forward& forward, const SampleSet& set, StageProgress& st,
                      const std::vector<size_t>& mine, const std::vector<size_t>* other, int epoch) {
  torch::Tensor loss = step_loss(c, forward, set, s, mine, other);
  st.optimizer.zero_grad();
  loss.backward();
  const double value = c.group ? allreduce_gradients(*c.group, st.params, loss) : loss.item<double>();
  st.optimizer.step();
  if (!std::isfinite(value))
    throw TrainError("stage " + s.name + " epoch " + std::to_string(epoch) + ": the loss is not finite (" +
                     std::to_string(value) + ")");
  return value;
}

// The epoch's tally after a step over `n` samples (fine-tuning: n per half).
void count_step(EpochSteps& done, double value, size_t n, bool finetune, int epoch, Progress& progress) {
  done.loss_sum += value * n;
  done.seen += static_cast<long>(n * (finetune ? 2 : 1));
  ++done.steps;
  char note[64];
  std::snprintf(note, sizeof note, "epoch %d loss %.4g", epoch, done.loss_sum / std::max<long>(1, done.seen / (finetune ? 2 : 1)));
  progress.note(note);
  progress.tick(static_cast<long>(n * (finetune ? 2 : 1)));
}

// Whether a stage's batches are moved by the arena's symmetries (train.augment): full-
// network stages whose inputs are the stacks themselves (not cached features or
// PE-N's cached network-A predictions, which belong to the unmoved stacks).
bool augments(const Context& c, const StageDef& s, const Forward& f) {
  return c.cfg.train.augment == Augment::Dihedral && s.mode == Mode::Full && !f.features.defined() &&
         !f.mate_predictions.defined();
}

// One optimiser step on a batch moved by the symmetries (seeded by the stage, the
// epoch, the step and the rank): the forward pass reads the moved copy.
double augmented_step(Context& c, const StageDef& s, Forward& forward, const SampleSet& set, StageProgress& st,
                      const std::vector<size_t>& mine, uint64_t seed, int epoch) {
  const SampleSet moved = dihedral_batch(set, mine, derive_seed(seed, static_cast<uint64_t>(c.rank())));
  forward.set = &moved;
  const double value = optimiser_step(c, s, forward, moved, st, all_of(moved), nullptr, epoch);
  forward.set = &set;
  return value;
}

// One epoch of optimiser steps over the epoch's shuffled batches.
EpochSteps train_epoch(Context& c, const StageDef& s, Forward& forward, const SampleSet& set, const StagePools& pools,
                       StageProgress& st, int epoch, int epochs, uint64_t stage_seed, Progress& progress) {
  const bool finetune = s.mode == Mode::FineTune;
  const int batch = c.cfg.train.batch;
  set_training(forward.net, s.mode);
  std::vector<std::vector<size_t>> batches, other;
  if (finetune) {
    for (auto& step : balanced_epoch(set, pools.train_pool, batch, derive_seed(stage_seed, epoch))) {
      batches.push_back(std::move(step.human));
      other.push_back(std::move(step.heuristic));
    }
  } else {
    batches = epoch_batches(pools.train_a, batch, derive_seed(stage_seed, epoch));
  }
  EpochSteps done;
  const long steps = static_cast<long>(batches.size());
  for (size_t k = 0; k < batches.size(); ++k) {
    set_learning_rate(st.optimizer, scheduled_lr(c.cfg.train, epoch * steps + static_cast<long>(k), epochs * steps,
                                                 stage_lr(c.cfg.train, s)));
    // Each rank its slice of the same global batch; gradients summed.
    const auto mine = local_batch(batches[k], c.group);
    if (!mine) continue;
    std::optional<std::vector<size_t>> mine_other;
    if (finetune) mine_other = c.group ? rank_slice(other[k], c.rank(), c.world()) : other[k];
    const uint64_t step_seed = derive_seed(derive_seed(stage_seed, epoch), 0xA06u + k);
    const double value =
        augments(c, s, forward)
            ? augmented_step(c, s, forward, set, st, *mine, step_seed, epoch)
            : optimiser_step(c, s, forward, set, st, *mine, mine_other ? &*mine_other : nullptr, epoch);
    count_step(done, value, batches[k].size(), finetune, epoch, progress);
  }
  return done;
}

// One epoch of optimiser steps over batches drawn from the training stream.
EpochSteps train_streamed_epoch(Context& c, const StageDef& s, Forward& forward, StageProgress& st, int epoch,
                                int epochs, uint64_t stage_seed, Progress& progress) {
  const int batch = c.cfg.train.batch;
  set_training(forward.net, s.mode);
  const long steps = c.stream_train->batches(batch);
  EpochSteps done;
  c.stream_train->for_each_batch(derive_seed(stage_seed, epoch), true, batch, [&](const SampleSet& b) {
    set_learning_rate(st.optimizer, scheduled_lr(c.cfg.train, epoch * steps + done.steps, epochs * steps));
    forward.set = &b;
    const uint64_t step_seed = derive_seed(derive_seed(stage_seed, epoch), 0xA06u + done.steps);
    const double value = augments(c, s, forward) ? augmented_step(c, s, forward, b, st, all_of(b), step_seed, epoch)
                                                 : optimiser_step(c, s, forward, b, st, all_of(b), nullptr, epoch);
    count_step(done, value, b.size_n(), false, epoch, progress);
    return true;
  });
  return done;
}

// The validation loss (fine-tuning: its two halves weighted as in training); the training
// loss where too few samples were held out.
double validation_loss(Context& c, const StageDef& s, Forward& forward, const StagePools& pools, double train_loss) {
  const int batch = c.cfg.train.batch;
  const bool mask = c.cfg.train.mask_padding;
  const double val = s.mode == Mode::FineTune
                         ? weigh_halves(c.cfg.train, mean_loss(forward, pools.val_a, s.target, batch, mask, c.group),
                                        mean_loss(forward, pools.val_b, s.target, batch, mask, c.group))
                         : mean_loss(forward, pools.val_a, s.target, batch, mask, c.group);
  return std::isnan(val) ? train_loss : val;
}

// The epoch's checkpoints (best when validation improved, last always, with the
// optimiser) and its metrics and log line.
void record_epoch(Context& c, const StageDef& s, PolicyNet& net, CheckpointMeta& meta, StageProgress& st, int epoch,
                  int epochs, double train_loss, double val, double samples_per_s, double comm0, long steps_done) {
  const std::string dir = c.run.stage_dir(s.name);
  meta.epoch = epoch;
  if (val < st.best_val) {
    st.best_val = val;
    meta.best_val = val;
    if (c.run.writer()) save_checkpoint(dir + "/best.pt", net, meta);
  }
  meta.best_val = st.best_val;
  if (c.run.writer()) {
    // The pair from one epoch, or neither: a resumed run continues the same run.
    std::ostringstream optimizer;
    torch::save(st.optimizer, optimizer);
    write_files_atomically({{dir + "/last_optim.pt", optimizer.str()}, {dir + "/last.pt", checkpoint_bytes(net, meta)}});
    if (c.cfg.train.keep_epochs) save_checkpoint(dir + "/epoch_" + std::to_string(epoch) + ".pt", net, meta);
  }
  c.run.metric(s.name, epoch, train_loss, val, samples_per_s);
  std::string comm;
  if (c.group) {
    const double per_step = (c.group->comm_seconds() - comm0) / std::max<long>(1, steps_done);
    c.run.distributed_metric(s.name, epoch, c.world(), samples_per_s, per_step);
    comm = " comm " + std::to_string(per_step * 1000) + " ms/step";
  }
  c.run.log("stage " + s.name + " epoch " + std::to_string(epoch) + " train " + std::to_string(train_loss) + " val " +
                std::to_string(val) + " (" + std::to_string(static_cast<long>(samples_per_s)) + " samples/s, " +
                std::to_string(epochs - 1 - epoch) + " epochs left)" + comm,
            true);
}

// Marks the stage done and returns its best epoch's network, from the writer.
PolicyNet finish_stage(Context& c, const StageDef& s, PolicyNet& net, double best_val) {
  const std::string dir = c.run.stage_dir(s.name);
  if (c.run.writer()) {
    std::ostringstream done;
    done << "best_val " << best_val << "\n";
    write_file_atomically(dir + "/inputs.txt", stage_inputs(c.request, s.id));
    write_file_atomically(dir + "/done", done.str());
  }
  PolicyNet result = c.run.writer() ? load_checkpoint(dir + "/best.pt") : net;
  if (c.group) {
    result->to(c.device);
    broadcast_module(*c.group, *result);
  }
  return result;
}

// The forward passes of BatchNorm's re-estimate: the first batches of a shuffled
// pass over the training pool, or of the training stream.
std::function<void(int)> recalibration_batches(Context& c, Forward& forward, const std::vector<size_t>& pool,
                                               uint64_t seed) {
  const int batch = c.cfg.train.batch;
  if (c.stream_train)
    return [&c, &forward, seed, batch](int batches) {
      int k = 0;
      c.stream_train->for_each_batch(seed, true, batch, [&](const SampleSet& b) {
        forward.set = &b;
        forward(all_of(b));
        return ++k < batches;
      });
    };
  return [&c, &forward, &pool, seed, batch](int batches) {
    const auto order = epoch_batches(pool, batch, seed);
    for (size_t k = 0; k < order.size() && static_cast<int>(k) < batches; ++k)
      if (const auto mine = local_batch(order[k], c.group)) forward(*mine);
  };
}

// The validation loss over the validation stream; the training loss where no
// episode was held out.
double streamed_validation_loss(Context& c, const StageDef& s, Forward& forward, double train_loss) {
  const double val = streamed_mean_loss(forward, *c.stream_val, s.target, c.cfg.train.batch, c.cfg.train.mask_padding);
  return std::isnan(val) ? train_loss : val;
}

// How D_heuristic's stacks are held (train.samples), chosen once per run folder:
// auto takes memory where the stacks fit in 60% of the available memory, and the
// choice is kept in samples.txt so a resumed run streams or not as it began.
SampleMode samples_mode(Context& c, const EpisodeCatalog& catalog) {
  const std::string kept_path = c.run.path("samples.txt");
  const double need = catalog.stack_memory(), have = available_memory();
  SampleMode mode = c.cfg.train.samples;
  // A resumed auto run keeps its first choice (an unreadable file: chosen again).
  if (const auto kept = read_file(kept_path); kept && c.request.resume && mode == SampleMode::Auto)
    mode = parse_choice<SampleMode>(kept->substr(0, kept->find('\n'))).value_or(SampleMode::Auto);
  if (mode == SampleMode::Auto) mode = have > 0 && need > 0.6 * have ? SampleMode::Stream : SampleMode::Memory;
  c.run.log("D_heuristic: " + std::to_string(catalog.samples()) + " samples in " + std::to_string(catalog.episodes.size()) +
                " episodes, " + memory_text(need) + " of stacks in memory (" + memory_text(have) +
                " available): " + choice_name(mode));
  if (mode == SampleMode::Memory && have > 0 && need > 0.9 * have)
    throw TrainError("train.samples=memory: D_heuristic's stacks take " + memory_text(need) + ", more than this machine has (" +
                     memory_text(have) + " available); use train.samples=stream");
  if (c.run.writer()) write_file_atomically(kept_path, choice_name(mode) + "\n");
  return mode;
}

// train.precision for this run folder, kept in precision.txt so a resumed run (on
// another machine, too) trains in the arithmetic it began with. Returns whether bf16.
bool training_precision(Context& c) {
  const std::string kept_path = c.run.path("precision.txt");
  const TrainPrecision precision =
      run_precision(c.cfg.train.precision, c.request.resume ? read_file(kept_path) : std::nullopt, c.device.is_cpu(),
                    c.group != nullptr);
  if (const std::string warning = bf16_emulation_warning(precision); !warning.empty() && c.run.writer())
    std::fprintf(stderr, "hns: warning: %s\n", warning.c_str());
  c.run.log("precision: " + choice_name(precision) + " (train.precision=" + choice_name(c.cfg.train.precision) +
                "; this CPU " +
                (cpu_has_bf16() ? "has" : "has no") + " bf16 hardware)");
  if (c.run.writer()) write_file_atomically(kept_path, choice_name(precision) + "\n");
  return precision == TrainPrecision::Bf16;
}

// Opens D_heuristic: returns true for the in-memory path (the caller loads it);
// streams its training and validation episodes otherwise.
bool open_heuristic_samples(Context& c) {
  const TrainConfig& t = c.cfg.train;
  const EpisodeCatalog catalog = catalog_episodes(c.request.heuristic, c.cfg, t.subset);
  if (samples_mode(c, catalog) == SampleMode::Memory) return true;
  if (c.group) throw TrainError("train.samples=stream: a distributed run holds its samples in memory (train.samples=memory)");
  // Validation by episode, as the in-memory split.
  const std::vector<uint8_t> is_val = validation_mask(static_cast<int>(catalog.episodes.size()), t.val_fraction, t.seed);
  std::vector<StreamEpisode> train, val;
  for (const auto& e : catalog.episodes) (is_val[e.index] ? val : train).push_back(e);
  c.stream_train = std::make_unique<SampleStream>(catalog, train, c.cfg, t.subset, t.buffer_samples, t.stream_workers);
  c.stream_val = std::make_unique<SampleStream>(catalog, val, c.cfg, t.subset, t.buffer_samples, t.stream_workers);
  c.run.log("D_heuristic streamed: " + std::to_string(c.stream_train->samples()) + " train, " +
            std::to_string(c.stream_val->samples()) + " val samples; a shuffle buffer of " +
            std::to_string(t.buffer_samples) + " (" + memory_text(static_cast<double>(t.buffer_samples) * catalog.stack_bytes) +
            "), " + std::to_string(t.stream_workers) + " render threads");
  return false;
}

// Trains one stage, resuming from its last checkpoint; returns its best network.
// Phases: reuse a finished stage, build the network, pools, resume, then per epoch
// steps, BatchNorm re-estimate, validation and checkpoints; finish.
PolicyNet run_stage(Context& c, const StageDef& s) {
  PolicyNet ready{nullptr};
  if (agree_stage_start(c, s, ready) == StageStart::Done) return ready;

  PolicyNet net = initial_net(c, s);
  prepare_for_training(net, c.device, c.cfg.observation.size, c.cfg.train.small_convs == SmallConvs::Dense);
  const bool finetune = s.mode == Mode::FineTune;
  // Streamed stages compute frozen features and network A's predictions on every
  // pass instead of caching them for the whole set.
  const bool streamed = !finetune && c.stream_train;
  const SampleSet& set = finetune ? c.human : c.heuristic;
  if (streamed ? c.stream_train->samples() == 0 : set.size_n() == 0) throw TrainError("stage " + s.name + ": no samples");
  Forward forward{net, &set, {}, c.device, c.channels_last(), {}, c.bf16};
  const StagePools pools = streamed ? StagePools{} : stage_pools(c, s, set);
  StageProgress st = resume_stage(c, s, net);
  CheckpointMeta meta = meta_for(c, s);
  if (!streamed && !trains_encoder(c.cfg.train, s))
    forward.features = cache_features(net, set, c.device, c.cfg.train.batch, c.channels_last(), c.bf16);
  if (!streamed && s.mode == Mode::Full && net->kind == NetKind::PeN)
    forward.mate_predictions =
        cache_mate_predictions(net, set, c.device, c.cfg.train.batch, c.channels_last(), c.bf16);

  const int epochs = finetune ? c.cfg.train.finetune_epochs : c.cfg.train.epochs;
  const uint64_t stage_seed = derive_seed(static_cast<uint64_t>(c.cfg.train.seed), std::hash<std::string>{}(s.name));
  // Per batch on a terminal: samples/s, ETA and the epoch's running loss.
  const long train_samples = streamed ? c.stream_train->samples() : static_cast<long>(pools.train_a.size());
  const long per_epoch = finetune ? 2 * train_samples : train_samples;
  Progress progress("train " + s.name, static_cast<long>(epochs - st.start_epoch) * per_epoch, "samples", c.run.writer());
  for (int epoch = st.start_epoch; epoch < epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    const double comm0 = c.group ? c.group->comm_seconds() : 0.0;
    const EpochSteps steps = streamed ? train_streamed_epoch(c, s, forward, st, epoch, epochs, stage_seed, progress)
                                      : train_epoch(c, s, forward, set, pools, st, epoch, epochs, stage_seed, progress);
    if (s.mode == Mode::Full)
      recalibrate_batchnorm(net, streamed || !pools.train_a.empty() ? c.cfg.train.bn_recalibrate : 0,
                            recalibration_batches(c, forward, pools.train_a, derive_seed(stage_seed, 0xB4 + epoch)));
    const double train_loss = steps.loss_sum / std::max<long>(1, train_samples);
    const double val = streamed ? streamed_validation_loss(c, s, forward, train_loss)
                                : validation_loss(c, s, forward, pools, train_loss);
    // A team stage's error slot by slot: the seeker's own move against its teammates'.
    if (!streamed && !c.group && !pools.val_a.empty() && (s.target == Target::Team || s.target == Target::Mates))
      c.run.log(slot_error_line(forward, pools.val_a, s, c.cfg.train, epoch), true);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    record_epoch(c, s, net, meta, st, epoch, epochs, train_loss, val, steps.seen / seconds, comm0, steps.steps);
  }
  progress.finish();
  c.run.log("stage " + s.name + ": peak RSS " + std::to_string(peak_rss_mib()) + " MiB");
  return finish_stage(c, s, net, st.best_val);
}

}  // namespace

std::string train(const TrainRequest& r) {
  const Config& cfg = r.cfg;
  check_device(cfg.train.device);
  check_train_request(r);
  set_torch_threads(cfg.train.threads);
  // A distributed run joins its group first: rank 0's checks below then end
  // every rank (they see rank 0 leave), not only rank 0.
  std::unique_ptr<ProcessGroup> group;
  if (r.dist.active()) group = std::make_unique<ProcessGroup>(r.dist);
  const BatchNormGroupScope sync_batchnorm(group.get());
  const bool writer = r.dist.writer();

  // A run folder holds one config: resuming with another is an error.
  const std::string config_yaml = to_yaml(cfg);
  const std::string config_path = r.out + "/config.yaml";
  if (writer) {
    fs::create_directories(r.out);
    if (fs::exists(config_path)) {
      if (!r.resume) throw TrainError(r.out + ": already holds a run; use --resume or another --out");
      // Threads, device, episode counts and evaluation keys may change; anything that shapes the result may not.
      if (const auto diff = first_config_difference(read_file(config_path).value_or(""), config_yaml, run_resume_free_keys()))
        throw TrainError(r.out + ": made with another config (" + *diff + "); --resume needs the same one");
    }
    write_file_atomically(config_path, config_yaml);
    std::string overrides;
    for (const auto& o : r.overrides) overrides += "- \"" + o + "\"\n";
    write_file_atomically(r.out + "/overrides.yaml", overrides.empty() ? "[]\n" : overrides);
  }
  if (group) group->barrier();

  Context c{r,  cfg, method_def(cfg.train.method), torch::Device(cfg.train.device == DeviceKind::Cuda ? torch::kCUDA : torch::kCPU),
            RunFolder(r.out, writer), {}, {}, {}, {}, StageId::IlLong, group.get()};
  if (group) c.run.log("distributed: " + std::to_string(group->size()) + " ranks over c10d/Gloo, master " +
                       r.dist.master_addr + ":" + std::to_string(r.dist.master_port));
  c.bf16 = training_precision(c);
  const std::vector<StageId> stages = stages_of(c.method, !r.human.empty());
  // What is still to train, as this rank sees the folders (ranks that do not share
  // the writer's filesystem load the data in any case).
  bool needs_heuristic = false;
  for (StageId s : stages)
    needs_heuristic |= s != StageId::FineTune && !fs::exists(c.run.stage_dir(stage_name(s)) + "/done") &&
                       !finished_elsewhere(r, s);
  if (needs_heuristic && open_heuristic_samples(c)) {
    c.heuristic = load_samples(r.heuristic, cfg, {cfg.train.subset, false});
    c.heuristic_split = split_by_episode(c.heuristic.episode, cfg.train.val_fraction, cfg.train.seed);
    c.run.log("D_heuristic: " + std::to_string(c.heuristic.size_n()) + " samples (" +
              std::to_string(c.heuristic_split.train.size()) + " train, " + std::to_string(c.heuristic_split.val.size()) +
              " val)");
  }
  // D_human only when a fine-tuning stage is still to train.
  const bool needs_human = stages.back() == StageId::FineTune &&
                           !fs::exists(c.run.stage_dir(stage_name(StageId::FineTune)) + "/done") &&
                           !finished_elsewhere(r, StageId::FineTune);
  if (!r.human.empty() && needs_human) {
    const EpisodeSelection selection{cfg.train.guidance_fraction, cfg.train.guidance_minutes};
    c.human = load_samples(r.human, cfg, {1.0, false}, selection);
    size_t human = 0;
    for (uint8_t h : c.human.human) human += h;
    c.run.log("D_human: " + std::to_string(select_episodes(r.human, selection).size()) + " episodes, " +
              std::to_string(c.human.size_n()) + " samples, " + std::to_string(human) + " human-controlled");
  }
  for (StageId id : stages) {
    c.run.log("stage " + stage_name(id));
    c.finished.insert_or_assign(id, run_stage(c, stage_def(id, c.method, cfg.train)));
    c.last_stage = id;
  }
  const std::string final_stage = stage_name(stages.back());
  const std::string policy = r.out + "/policy.pt";
  if (writer) {
    copy_file_atomically(c.run.stage_dir(final_stage) + "/best.pt", policy);
    c.run.log("policy: " + policy + " (stage " + final_stage + ")");
  }
  // Nobody leaves before the policy is in place.
  if (group) group->barrier();
  return policy;
}

}  // namespace hns
