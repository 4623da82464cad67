#include "hns/learn/train.hpp"

#include <sys/resource.h>

#include <chrono>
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
#include "stream.hpp"
#include "hns/learn/model.hpp"
#include "hns/learn/samples.hpp"
#include "hns/sim/rng.hpp"
#include "hns/util/files.hpp"
#include "hns/util/progress.hpp"

namespace fs = std::filesystem;

namespace hns {

namespace {

enum class Mode { Full, Head, FineTune };

struct StageDef {
  std::string name;
  NetKind kind = NetKind::Single;
  int outputs = 2;
  Target target = Target::OwnLong;
  Mode mode = Mode::Full;
};

// The seven methods, each described once: the stages it trains on D_heuristic
// (in order), how it uses D_human, its final network and its fine-tuning target.
// FineTune::Required: il-ft, il-long-ft; Expected: the PE methods, which skip it only on --no-finetune.
enum class FineTune { None, Required, Expected };
struct MethodDef {
  std::string name;
  std::vector<std::string> stages;
  FineTune fine_tune = FineTune::Expected;
  NetKind kind = NetKind::Single;
  Target finetune_target = Target::OwnLong;
};

const MethodDef& method_def(const std::string& name) {
  static const std::vector<MethodDef> methods{
      {"il", {"il"}, FineTune::None},
      {"il-long", {"il-long"}, FineTune::None},
      {"il-ft", {"il"}, FineTune::Required, NetKind::Single, Target::OwnIl},
      {"il-long-ft", {"il-long"}, FineTune::Required},
      {"pe-t", {"team", "pe-t-head"}, FineTune::Expected},
      {"pe-n", {"mates", "pe-n"}, FineTune::Expected, NetKind::PeN},
      {"pe-h", {"il-long", "mates", "pe-h-head"}, FineTune::Expected, NetKind::PeH},
  };
  for (const auto& m : methods)
    if (m.name == name) return m;
  throw TrainError("unknown method '" + name + "'");
}

StageDef stage_def(const std::string& name, const std::string& method, const TrainConfig& t) {
  // A head stage that trains its encoders too (train.head_encoders) is a full stage.
  const Mode head_mode = t.head_encoders == "trained" ? Mode::Full : Mode::Head;
  if (name == "il") return {name, NetKind::Single, 2, Target::OwnIl, Mode::Full};
  if (name == "il-long") return {name, NetKind::Single, 2, Target::OwnLong, Mode::Full};
  if (name == "team") return {name, NetKind::Single, 8, Target::Team, Mode::Full};
  if (name == "mates") return {name, NetKind::Single, 6, Target::Mates, Mode::Full};
  if (name == "pe-t-head") return {name, NetKind::Single, 2, Target::OwnLong, head_mode};
  if (name == "pe-n") return {name, NetKind::PeN, 2, Target::OwnLong, Mode::Full};
  if (name == "pe-h-head") return {name, NetKind::PeH, 2, Target::OwnLong, head_mode};
  if (name == "ft") {
    const MethodDef& m = method_def(method);
    return {name, m.kind, 2, m.finetune_target, Mode::FineTune};
  }
  throw TrainError("unknown stage '" + name + "'");
}

// Run folder: config, overrides, metrics.csv, log, stages/<name>/{best,last}.pt.
// Only the writer (rank 0 of a distributed run) writes it.
class RunFolder {
 public:
  RunFolder(std::string root, bool writer) : root_(std::move(root)), writer_(writer) {}
  bool writer() const { return writer_; }
  std::string stage_dir(const std::string& stage) const { return root_ + "/stages/" + stage; }
  std::string path(const std::string& name) const { return root_ + "/" + name; }
  // Off a terminal only `always` lines (one per epoch) reach stderr: logs of batch
  // jobs stay short, and the run folder's log.txt has every line.
  void log(const std::string& line, bool always = false) const {
    if (!writer_) return;
    append_to_file(path("log.txt"), line + "\n");
    if (isatty(fileno(stderr)))
      std::cerr << "\r\033[K" << line << "\n";  // over a progress line
    else if (always)
      std::cerr << line << "\n";
  }
  void metric(const std::string& stage, int epoch, double train, double val, double rate) const {
    append_row("metrics.csv", "stage,epoch,train_loss,val_loss,samples_per_s", stage, epoch, train, val, rate);
  }
  void distributed_metric(const std::string& stage, int epoch, int world, double rate, double comm_per_step) const {
    append_row("distributed.csv", "stage,epoch,world_size,samples_per_s,comm_s_per_step", stage, epoch, world, rate,
               comm_per_step);
  }

 private:
  // One CSV row, the header first when the file is new.
  template <class... Values>
  void append_row(const std::string& name, const char* header, const std::string& stage, const Values&... values) const {
    if (!writer_) return;
    std::ostringstream row;
    if (!fs::exists(path(name))) row << header << "\n";
    row << stage;
    ((row << "," << values), ...);
    row << "\n";
    append_to_file(path(name), row.str());
  }

  std::string root_;
  bool writer_ = true;
};

struct Context {
  const TrainRequest& request;
  const Config& cfg;
  torch::Device device;
  RunFolder run;
  SampleSet heuristic, human;
  Split heuristic_split;
  std::map<std::string, PolicyNet> finished;  // stage name -> its best network
  std::string last_stage;                     // the stage finished most recently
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
};

CheckpointMeta meta_for(const Context& c, const StageDef& s) {
  CheckpointMeta m;
  m.method = c.cfg.train.method;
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

torch::Tensor gather_input(const SampleSet& set, const std::vector<size_t>& idx, const torch::Device& device,
                           bool channels_last) {
  std::vector<const uint8_t*> stacks(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) stacks[i] = set.stack(idx[i]);
  return to_input(stacks, set.frames * 4, set.size, device, channels_last);
}

// `compute` (a frozen part of the network) for every sample of a set, once, in
// eval mode and in batches.
template <class Compute>
torch::Tensor cache_per_sample(PolicyNet& net, const SampleSet& set, const torch::Device& device, int batch,
                               bool channels_last, const char* what, Compute compute) {
  torch::NoGradGuard no_grad;
  net->eval();
  std::vector<torch::Tensor> parts;
  Progress progress(what, static_cast<long>(set.size_n()), "samples");
  for (size_t start = 0; start < set.size_n(); start += batch) {
    std::vector<size_t> idx;
    for (size_t i = start; i < std::min(set.size_n(), start + batch); ++i) idx.push_back(i);
    parts.push_back(compute(gather_input(set, idx, device, channels_last)));
    progress.tick(static_cast<long>(idx.size()));
  }
  return torch::cat(parts, 0);
}

// The head's inputs for every sample of a set, computed once with the frozen encoders.
torch::Tensor cache_features(PolicyNet& net, const SampleSet& set, const torch::Device& device, int batch,
                             bool channels_last) {
  return cache_per_sample(net, set, device, batch, channels_last, "encode features",
                          [&](const torch::Tensor& x) { return net->features(x); });
}

// PE-N's frozen network A on every sample, once: it is in eval mode and frozen, so
// its predictions are the same on every pass (a quarter of each step's work).
torch::Tensor cache_mate_predictions(PolicyNet& net, const SampleSet& set, const torch::Device& device, int batch,
                                     bool channels_last) {
  return cache_per_sample(net, set, device, batch, channels_last, "network A",
                          [&](const torch::Tensor& x) { return net->mate_predictions(x); });
}

torch::Tensor rows_of(const torch::Tensor& cache, const std::vector<size_t>& idx, const torch::Device& device) {
  const torch::Tensor rows = torch::tensor(std::vector<int64_t>(idx.begin(), idx.end()), torch::kInt64);
  return cache.index_select(0, rows.to(device));
}

// A forward pass over some samples of one set: full network, cached features, or
// (PE-N) the trained encoder beside network A's cached predictions.
struct Forward {
  PolicyNet net;
  const SampleSet* set = nullptr;
  torch::Tensor features;  // defined in head-only modes
  torch::Device device;
  bool channels_last = false;
  torch::Tensor mate_predictions;  // defined in PE-N's full stage
  torch::Tensor operator()(const std::vector<size_t>& idx) {
    if (features.defined()) return net->head_forward(rows_of(features, idx, device));
    const torch::Tensor x = gather_input(*set, idx, device, channels_last);
    if (mate_predictions.defined()) return net->head_forward(net->features_given(x, rows_of(mate_predictions, idx, device)));
    return net->forward(x);
  }
};

// The mean loss over a pool. In a distributed run each rank takes every W-th
// sample and the sums are all-reduced.
double mean_loss(Forward& f, const std::vector<size_t>& all, Target t, int batch, bool mask_padding,
                 ProcessGroup* group) {
  if (all.empty()) return std::nan("");
  std::vector<size_t> mine;
  if (group)
    for (size_t i = group->rank(); i < all.size(); i += group->size()) mine.push_back(all[i]);
  const std::vector<size_t>& pool = group ? mine : all;
  torch::NoGradGuard no_grad;
  f.net->eval();
  double sum = 0, count = 0;
  for (size_t s = 0; s < pool.size(); s += batch) {
    std::vector<size_t> idx(pool.begin() + s, pool.begin() + std::min(pool.size(), s + batch));
    const SquaredError e = squared_error(f(idx), *f.set, idx, t, mask_padding);
    sum += e.sum.item<double>();
    count += e.count;
  }
  if (group) {
    torch::Tensor sums = torch::tensor({sum, count}, torch::kFloat64);
    group->allreduce_sum(sums);
    sum = sums[0].item<double>();
    count = sums[1].item<double>();
  }
  return sum / std::max(1.0, count);
}

// This rank's part of a global batch; a distributed run skips (on every rank
// alike) a last batch smaller than the group.
std::optional<std::vector<size_t>> local_batch(const std::vector<size_t>& batch, ProcessGroup* group) {
  if (!group) return batch;
  if (batch.size() < static_cast<size_t>(group->size())) return std::nullopt;
  return rank_slice(batch, group->rank(), group->size());
}

// The encoders a full stage trains: PE-H's second encoder too, unless frozen
// (PE-N's teammate network A is).
std::vector<torch::nn::Module*> trained_encoders(PolicyNet& net) {
  std::vector<torch::nn::Module*> out{net->encoder.ptr().get()};
  if (net->mates_encoder && net->mates_encoder->parameters().front().requires_grad())
    out.push_back(net->mates_encoder.ptr().get());
  return out;
}

// Train mode for what this stage trains only: frozen networks (PE-N's teammate
// network A, every encoder of a head-only stage) keep their BatchNorm statistics.
void set_training(PolicyNet& net, Mode mode) {
  net->eval();
  if (mode == Mode::Full)
    for (auto* e : trained_encoders(net)) e->train();
  if (net->head)
    net->head->train();
  else
    net->pen_head->train();
}

// BatchNorm statistics as an exact average over bn_recalibrate training batches of
// the weights as they are now: the running averages (momentum 0.1) lag behind the
// weights, which made validation, best-checkpoint choice and acting disagree with
// training. Only the encoder a stage trains is re-estimated.
// `run_batches(n)` makes the forward passes of n training batches.
void recalibrate_batchnorm(PolicyNet& net, int batches, const std::function<void(int)>& run_batches) {
  if (batches <= 0) return;
  std::vector<SyncBatchNorm2dImpl*> norms;
  for (auto* e : trained_encoders(net))
    for (auto& m : e->modules(false))
      if (auto* bn = m->as<SyncBatchNorm2d>()) norms.push_back(bn);
  for (auto* bn : norms) {
    bn->reset_running_stats();
    bn->momentum = c10::nullopt;  // cumulative average over the batches below
  }
  {
    torch::NoGradGuard no_grad;
    net->eval();
    for (auto* e : trained_encoders(net)) e->train();
    run_batches(batches);
  }
  for (auto* bn : norms) bn->momentum = 0.1;
  net->eval();
}

void set_learning_rate(torch::optim::Adam& optimizer, double lr) {
  for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
}

// Builds a stage's network from the stages before it.
PolicyNet initial_net(Context& c, const StageDef& s) {
  torch::manual_seed(static_cast<uint64_t>(c.cfg.train.seed) + std::hash<std::string>{}(s.name) % 1000);
  PolicyNet net(s.kind, c.channels(), s.outputs);
  auto need = [&](const std::string& name) -> PolicyNet& {
    auto it = c.finished.find(name);
    if (it == c.finished.end()) throw TrainError("stage '" + s.name + "' needs stage '" + name + "' first");
    return it->second;
  };
  if (s.name == "pe-t-head") {
    copy_parameters(*net->encoder, *need("team")->encoder);
    if (s.mode == Mode::Head) net->freeze_encoders();
  } else if (s.name == "pe-n") {
    copy_parameters(*net->mates_encoder, *need("mates")->encoder);
    copy_parameters(*net->mates_head, *need("mates")->head);
    for (auto& p : net->mates_encoder->parameters()) p.set_requires_grad(false);
    for (auto& p : net->mates_head->parameters()) p.set_requires_grad(false);
  } else if (s.name == "pe-h-head") {
    copy_parameters(*net->encoder, *need("il-long")->encoder);
    copy_parameters(*net->mates_encoder, *need("mates")->encoder);
    if (s.mode == Mode::Head) net->freeze_encoders();
  } else if (s.name == "ft") {
    // The stage before it in the method's order, its encoders frozen.
    copy_parameters(*net, *need(c.last_stage));
    net->freeze_encoders();
  }
  net->to(c.device);
  return net;
}

// The keys a finished D_heuristic stage does not depend on: the method that ran
// it, the fine-tuning settings, the other commands' sections, and what a resume may
// change. Every other key (epochs, subset, head_encoders, observation, ...) must match.
std::vector<std::string> stage_free_keys() {
  std::vector<std::string> keys = resume_free_keys();
  keys.insert(keys.end(), {"train.method", "train.finetune_epochs", "train.guidance_fraction", "train.guidance_minutes", "collect.", "eval.",
                           "guide."});
  return keys;
}

// The datasets a stage learned from, one "kind path bytes" line each (stages/NAME/
// inputs.txt): a stage is reused only from a run that trained it on the same files.
std::string stage_inputs(const TrainRequest& r, const std::string& stage) {
  std::string note;
  auto add = [&](const char* kind, const std::vector<std::string>& paths) {
    for (const auto& p : paths) {
      std::error_code ec;
      const auto bytes = fs::file_size(p, ec);
      note += std::string(kind) + " " + fs::weakly_canonical(p).string() + " " + std::to_string(ec ? 0 : bytes) + "\n";
    }
  };
  // Fine-tuning batches draw from D_human only; the other stages from D_heuristic.
  if (stage == "ft")
    add("human", r.human);
  else
    add("heuristic", r.heuristic);
  return note;
}

// The stage folder of the first --from run that finished this stage with settings
// that shape it like this run's, on the same datasets. Every method has its own
// fine-tuning stage, which depends on everything: "ft" is only taken from a run made
// with the same config and D_human files (a run without inputs.txt, from before
// it was written, gives its D_heuristic stages but not its fine-tuning).
std::optional<std::string> finished_elsewhere(const TrainRequest& r, const std::string& stage) {
  const std::string config = to_yaml(r.cfg);
  for (const auto& run : r.from) {
    const std::string dir = run + "/stages/" + stage;
    if (!fs::exists(dir + "/done")) continue;
    const std::string stored = read_file(run + "/config.yaml").value_or("");
    if (first_config_difference(stored, config, stage == "ft" ? resume_free_keys() : stage_free_keys())) continue;
    const std::optional<std::string> inputs = read_file(dir + "/inputs.txt");
    if (inputs ? *inputs != stage_inputs(r, stage) : stage == "ft") continue;
    return dir;
  }
  return std::nullopt;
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
  if (const auto reusable = finished_elsewhere(c.request, s.name)) {
    const std::string source = *reusable + "/best.pt";
    const CheckpointMeta reused = read_checkpoint_meta(source);
    check_input_spec(reused, c.cfg.observation, source);
    if (reused.targets != c.cfg.train.targets)
      throw TrainError(source + ": trained on " + reused.targets + " targets, but the config gives train.targets=" +
                       c.cfg.train.targets);
    copy_file_atomically(source, best);
    write_file_atomically(dir + "/inputs.txt", stage_inputs(c.request, s.name));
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

// A step's loss: the mean squared error of the batch (fine-tuning: half human,
// half heuristic). In a distributed run `mine` is this rank's slice and the counts
// are the global batch's, so summing the ranks' gradients gives the gradient of
// the global mean.
torch::Tensor step_loss(Context& c, Forward& forward, const SampleSet& set, const StageDef& s,
                        const std::vector<size_t>& mine, const std::vector<size_t>* mine_other) {
  const bool mask = c.cfg.train.mask_padding;
  const SquaredError a = squared_error(forward(mine), set, mine, s.target, mask, c.cfg.train.team_own_weight);
  SquaredError b{torch::zeros({}), 0};
  if (mine_other) b = squared_error(forward(*mine_other), set, *mine_other, s.target, mask);
  double count_a = a.count, count_b = b.count;
  if (c.group) {
    torch::Tensor counts = torch::tensor({count_a, count_b}, torch::kFloat64);
    c.group->allreduce_sum(counts);
    count_a = counts[0].item<double>();
    count_b = counts[1].item<double>();
  }
  torch::Tensor loss = a.sum / std::max(1.0, count_a);
  if (mine_other) loss = 0.5 * loss + 0.5 * (b.sum / std::max(1.0, count_b));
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

// The trained parameters and their optimiser, resumed from the stage's last
// checkpoint when there is one; every rank starts from the writer's state.
StageProgress resume_stage(Context& c, const StageDef& s, PolicyNet& net) {
  const std::string dir = c.run.stage_dir(s.name);
  const std::string best = dir + "/best.pt", last = dir + "/last.pt", optim_path = dir + "/last_optim.pt";
  std::vector<torch::Tensor> params;
  for (auto& p : (s.mode == Mode::Full ? net->parameters() : net->head_parameters()))
    if (p.requires_grad()) params.push_back(p);
  StageProgress st{params, torch::optim::Adam(params, torch::optim::AdamOptions(c.cfg.train.lr))};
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
    set_learning_rate(st.optimizer, scheduled_lr(c.cfg.train, epoch * steps + static_cast<long>(k), epochs * steps));
    // Each rank its slice of the same global batch; gradients summed.
    const auto mine = local_batch(batches[k], c.group);
    if (!mine) continue;
    std::optional<std::vector<size_t>> mine_other;
    if (finetune) mine_other = c.group ? rank_slice(other[k], c.rank(), c.world()) : other[k];
    const double value = optimiser_step(c, s, forward, set, st, *mine, mine_other ? &*mine_other : nullptr, epoch);
    count_step(done, value, batches[k].size(), finetune, epoch, progress);
  }
  return done;
}

// Sample indices 0..n-1: every sample of a streamed batch.
std::vector<size_t> all_of(const SampleSet& batch) {
  std::vector<size_t> idx(batch.size_n());
  std::iota(idx.begin(), idx.end(), 0);
  return idx;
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
    const double value = optimiser_step(c, s, forward, b, st, all_of(b), nullptr, epoch);
    count_step(done, value, b.size_n(), false, epoch, progress);
    return true;
  });
  return done;
}

// The mean loss over the validation stream, in order.
double streamed_mean_loss(Forward& f, SampleStream& stream, Target t, int batch, bool mask_padding) {
  if (stream.samples() == 0) return std::nan("");
  torch::NoGradGuard no_grad;
  f.net->eval();
  double sum = 0, count = 0;
  stream.for_each_batch(0, false, batch, [&](const SampleSet& b) {
    f.set = &b;
    const std::vector<size_t> idx = all_of(b);
    const SquaredError e = squared_error(f(idx), b, idx, t, mask_padding);
    sum += e.sum.item<double>();
    count += e.count;
    return true;
  });
  return sum / std::max(1.0, count);
}

// The validation loss (fine-tuning: the mean of its two halves); the training
// loss where too few samples were held out.
double validation_loss(Context& c, const StageDef& s, Forward& forward, const StagePools& pools, double train_loss) {
  const int batch = c.cfg.train.batch;
  const bool mask = c.cfg.train.mask_padding;
  const double val = s.mode == Mode::FineTune ? 0.5 * mean_loss(forward, pools.val_a, s.target, batch, mask, c.group) +
                                                    0.5 * mean_loss(forward, pools.val_b, s.target, batch, mask, c.group)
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
    write_file_atomically(dir + "/inputs.txt", stage_inputs(c.request, s.name));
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

// The process's peak resident memory so far (the kernel's high-water mark).
long peak_rss_mib() {
  struct rusage usage {};
  ::getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

// Bytes of memory this process may still take (MemAvailable), or 0 if unknown.
double available_memory() {
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  double kib = 0;
  while (std::getline(meminfo, line))
    if (std::sscanf(line.c_str(), "MemAvailable: %lf kB", &kib) == 1) return kib * 1024.0;
  return 0;
}

std::string memory_text(double bytes) {
  char text[32];
  if (bytes < 1024.0 * 1024.0 * 1024.0)
    std::snprintf(text, sizeof text, "%.1f MiB", bytes / (1024.0 * 1024.0));
  else
    std::snprintf(text, sizeof text, "%.2f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return text;
}

// How D_heuristic's stacks are held (train.samples), chosen once per run folder:
// auto takes memory where the stacks fit in 60% of the available memory, and the
// choice is kept in samples.txt so a resumed run streams or not as it began.
std::string samples_mode(Context& c, const EpisodeCatalog& catalog) {
  const std::string kept_path = c.run.path("samples.txt");
  const double need = catalog.stack_memory(), have = available_memory();
  std::string mode = c.cfg.train.samples;
  if (const auto kept = read_file(kept_path); kept && c.request.resume && mode == "auto") mode = kept->substr(0, kept->find('\n'));
  if (mode == "auto") mode = have > 0 && need > 0.6 * have ? "stream" : "memory";
  c.run.log("D_heuristic: " + std::to_string(catalog.samples()) + " samples in " + std::to_string(catalog.episodes.size()) +
                " episodes, " + memory_text(need) + " of stacks in memory (" + memory_text(have) + " available): " + mode);
  if (mode == "memory" && have > 0 && need > 0.9 * have)
    throw TrainError("train.samples=memory: D_heuristic's stacks take " + memory_text(need) + ", more than this machine has (" +
                     memory_text(have) + " available); use train.samples=stream");
  if (c.run.writer()) write_file_atomically(kept_path, mode + "\n");
  return mode;
}

// Opens D_heuristic: returns true for the in-memory path (the caller loads it);
// streams its training and validation episodes otherwise.
bool open_heuristic_samples(Context& c) {
  const TrainConfig& t = c.cfg.train;
  const EpisodeCatalog catalog = catalog_episodes(c.request.heuristic, c.cfg, t.subset);
  if (samples_mode(c, catalog) == "memory") return true;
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
  prepare_for_training(net, c.device, c.cfg.observation.size, c.cfg.train.small_convs == "dense");
  const bool finetune = s.mode == Mode::FineTune;
  // Streamed stages compute frozen features and network A's predictions on every
  // pass instead of caching them for the whole set.
  const bool streamed = !finetune && c.stream_train;
  const SampleSet& set = finetune ? c.human : c.heuristic;
  if (streamed ? c.stream_train->samples() == 0 : set.size_n() == 0) throw TrainError("stage " + s.name + ": no samples");
  Forward forward{net, &set, {}, c.device, c.channels_last()};
  const StagePools pools = streamed ? StagePools{} : stage_pools(c, s, set);
  StageProgress st = resume_stage(c, s, net);
  CheckpointMeta meta = meta_for(c, s);
  if (!streamed && s.mode != Mode::Full)
    forward.features = cache_features(net, set, c.device, c.cfg.train.batch, c.channels_last());
  if (!streamed && s.mode == Mode::Full && net->kind == NetKind::PeN)
    forward.mate_predictions = cache_mate_predictions(net, set, c.device, c.cfg.train.batch, c.channels_last());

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
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    record_epoch(c, s, net, meta, st, epoch, epochs, train_loss, val, steps.seen / seconds, comm0, steps.steps);
  }
  progress.finish();
  c.run.log("stage " + s.name + ": peak RSS " + std::to_string(peak_rss_mib()) + " MiB");
  return finish_stage(c, s, net, st.best_val);
}

}  // namespace

double scheduled_lr(const TrainConfig& t, long step, long total) {
  if (t.lr_schedule != "cosine" || total <= 0) return t.lr;
  return 0.5 * t.lr * (1.0 + std::cos(M_PI * static_cast<double>(step) / static_cast<double>(total)));
}

std::vector<std::string> method_stages(const std::string& method, bool with_human) {
  const MethodDef& m = method_def(method);
  std::vector<std::string> stages = m.stages;
  if (m.fine_tune != FineTune::None && with_human) stages.push_back("ft");
  return stages;
}

void check_device(const std::string& device) {
  if (device == "cuda" && !torch::cuda::is_available())
    throw TrainError("--device cuda: this LibTorch has no CUDA (build with -DTorch_DIR=<a CUDA LibTorch>)");
}

void check_train_request(const TrainRequest& r) {
  const std::string& method = r.cfg.train.method;
  const MethodDef& m = method_def(method);
  if (m.fine_tune == FineTune::Required && r.human.empty())
    throw TrainError("method " + method + " fine-tunes on D_human: give --human");
  // A PE method without D_human is not the paper's method: only on request.
  if (m.fine_tune == FineTune::Expected && r.human.empty() && !r.no_finetune)
    throw TrainError("method " + method +
                     " fine-tunes on D_human: give --human, or --no-finetune for its D_heuristic stages only");
  if (r.no_finetune && !r.human.empty()) throw TrainError("--no-finetune and --human: give one of them");
}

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

  Context c{r, cfg, torch::Device(cfg.train.device == "cuda" ? torch::kCUDA : torch::kCPU), RunFolder(r.out, writer), {}, {}, {}, {}, {},
            group.get()};
  if (group) c.run.log("distributed: " + std::to_string(group->size()) + " ranks over c10d/Gloo, master " +
                       r.dist.master_addr + ":" + std::to_string(r.dist.master_port));
  const auto stages = method_stages(cfg.train.method, !r.human.empty());
  // What is still to train, as this rank sees the folders (ranks that do not share
  // the writer's filesystem load the data in any case).
  bool needs_heuristic = false;
  for (const auto& s : stages) needs_heuristic |= s != "ft" && !fs::exists(c.run.stage_dir(s) + "/done") &&
                                                 !finished_elsewhere(r, s);
  if (needs_heuristic && open_heuristic_samples(c)) {
    c.heuristic = load_samples(r.heuristic, cfg, {cfg.train.subset, false});
    c.heuristic_split = split_by_episode(c.heuristic.episode, cfg.train.val_fraction, cfg.train.seed);
    c.run.log("D_heuristic: " + std::to_string(c.heuristic.size_n()) + " samples (" +
              std::to_string(c.heuristic_split.train.size()) + " train, " + std::to_string(c.heuristic_split.val.size()) +
              " val)");
  }
  // D_human only when a fine-tuning stage is still to train.
  const bool needs_human = std::find(stages.begin(), stages.end(), "ft") != stages.end() &&
                           !fs::exists(c.run.stage_dir("ft") + "/done") && !finished_elsewhere(r, "ft");
  if (!r.human.empty() && needs_human) {
    const EpisodeSelection selection{cfg.train.guidance_fraction, cfg.train.guidance_minutes};
    c.human = load_samples(r.human, cfg, {1.0, false}, selection);
    size_t human = 0;
    for (uint8_t h : c.human.human) human += h;
    c.run.log("D_human: " + std::to_string(select_episodes(r.human, selection).size()) + " episodes, " +
              std::to_string(c.human.size_n()) + " samples, " + std::to_string(human) + " human-controlled");
  }
  for (const auto& name : stages) {
    c.run.log("stage " + name);
    c.finished.insert_or_assign(name, run_stage(c, stage_def(name, cfg.train.method, cfg.train)));
    c.last_stage = name;
  }
  const std::string final_stage = stages.back();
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
