#include "net_modes.hpp"

#include "checkpoint.hpp"

namespace hns {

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

// Fine-tuning's trained part of the seeker's own encoder (train.finetune_encoder).
void unfreeze_for_finetune(EncoderImpl& encoder, FinetuneEncoder part) {
  if (part == FinetuneEncoder::All)
    for (auto& p : encoder.parameters()) p.set_requires_grad(true);
  else if (part == FinetuneEncoder::Layer4)
    for (auto& p : encoder.layer4->parameters()) p.set_requires_grad(true);
}

// train.pet_head = team: PE-N's network A made of the team stage's network, frozen:
// its encoder, and its head's rows for the teammates' pairs (the team target's 2..7).
void use_team_as_network_a(PolicyNetImpl& net, PolicyNetImpl& team) {
  torch::NoGradGuard no_grad;
  copy_parameters(*net.mates_encoder, *team.encoder);
  net.mates_head->fc1->weight.copy_(team.head->fc1->weight);
  net.mates_head->fc1->bias.copy_(team.head->fc1->bias);
  net.mates_head->fc2->weight.copy_(team.head->fc2->weight);
  net.mates_head->fc2->bias.copy_(team.head->fc2->bias);
  net.mates_head->fc3->weight.copy_(team.head->fc3->weight.narrow(0, 2, 6));
  net.mates_head->fc3->bias.copy_(team.head->fc3->bias.narrow(0, 2, 6));
  for (auto& p : net.mates_encoder->parameters()) p.set_requires_grad(false);
  for (auto& p : net.mates_head->parameters()) p.set_requires_grad(false);
}

}  // namespace hns
