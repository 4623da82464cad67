#pragma once
// Which parts of a policy network a training stage moves: the encoders a full stage
// trains, train mode for those only, BatchNorm statistics re-estimated for them, the
// part of the encoder fine-tuning unfreezes, and the optimiser's learning rate.
#include <functional>
#include <string>
#include <vector>

#include "hns/learn/model.hpp"
#include "methods.hpp"

namespace hns {

std::vector<torch::nn::Module*> trained_encoders(PolicyNet& net);
void set_training(PolicyNet& net, Mode mode);
void recalibrate_batchnorm(PolicyNet& net, int batches, const std::function<void(int)>& run_batches);
void set_learning_rate(torch::optim::Adam& optimizer, double lr);
void unfreeze_for_finetune(EncoderImpl& encoder, FinetuneEncoder part);
// train.pet_head = team: `net` (PE-N's kind) gets the team stage's network as its
// frozen network A.
void use_team_as_network_a(PolicyNetImpl& net, PolicyNetImpl& team);

}  // namespace hns
