// Learning: targets, subsets, splits, balanced fine-tuning batches, network
// shapes, overfitting a tiny batch, checkpoints, and a fine-tuning run.
#include <ATen/autocast_mode.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <fstream>
#include <cstring>
#include <numeric>
#include <set>
#include <tuple>

#include "../../src/learn/autocast.hpp"
#include "../../src/learn/checkpoint.hpp"
#include "../../src/learn/int8.hpp"
#include "../../src/learn/loss.hpp"
#include "../../src/learn/stream.hpp"
#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"
#include "hns/eval/runner.hpp"
#include "hns/guide/record.hpp"
#include "hns/learn/model.hpp"
#include "hns/learn/policy.hpp"
#include "hns/learn/samples.hpp"
#include "hns/learn/analyze.hpp"
#include "hns/learn/train.hpp"
#include "hns/util/files.hpp"
#include "learn_helpers.hpp"

namespace fs = std::filesystem;

namespace hns {
namespace {

// net saved as an IL-Long checkpoint for 5 frames of 32 x 32; returns its path.
std::string save_il_long_32(PolicyNet& net, const std::string& name) {
  CheckpointMeta meta;
  meta.method = "il-long";
  meta.stage = "il-long";
  meta.size = 32;
  const std::string path = scratch(name);
  save_checkpoint(path, net, meta);
  return path;
}


TEST(Targets, HorizonsSortingAndPadding) {
  const EpisodeRecord r = hand_made_episode(20);
  const TrainConfig cfg;
  const SampleTargets t = make_targets(r, 3, 1, cfg);
  EXPECT_FLOAT_EQ(t.own_il[0], 10 + 4 * 2);   // t + 1
  EXPECT_FLOAT_EQ(t.own_long[0], 10 + 8 * 2); // t + 5
  EXPECT_FLOAT_EQ(t.own_long[1], -1);
  // At t + 5 = 8: seeker 0 at x 8, seeker 1 at 26, seeker 2 at 44: from seeker 1, itself first,
  // then seeker 2 (18 m) and seeker 0 (18 m + ...) by distance.
  EXPECT_FLOAT_EQ(t.team[0], 26);
  EXPECT_FLOAT_EQ(t.team[2], 8);   // |26-8| = 18 vs |44-26| = 18 (+ y): seeker 0 at dy 1, seeker 2 at dy 1 -> stable order
  EXPECT_FLOAT_EQ(t.team[4], 44);
  EXPECT_FLOAT_EQ(t.team[6], -30);  // padded to 4 seekers
  EXPECT_FLOAT_EQ(t.team[7], -30);
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(t.mates[k], t.team[k + 2]);
  // Near the end the horizon stops at the last recorded step.
  EXPECT_FLOAT_EQ(make_targets(r, 18, 0, cfg).own_long[0], 20);
}

TEST(Targets, RelativeTargetsAreOffsetsFromNowAndKeepThePadding) {
  const EpisodeRecord r = hand_made_episode(20);
  TrainConfig cfg;
  cfg.targets = Targets::Relative;
  const SampleTargets t = make_targets(r, 3, 1, cfg);  // seeker 1 is at (16, -1) at t = 3
  EXPECT_FLOAT_EQ(t.own_il[0], 2 * 1);   // one step at 2 m per step
  EXPECT_FLOAT_EQ(t.own_long[0], 2 * 5);
  EXPECT_FLOAT_EQ(t.own_long[1], 0);
  EXPECT_FLOAT_EQ(t.team[2], 8 - 16);    // seeker 0 at x 8, seen from x 16
  EXPECT_FLOAT_EQ(t.team[3], 0 - -1);
  EXPECT_FLOAT_EQ(t.team[6], -30);       // padding is the sentinel in either frame
  EXPECT_EQ(t.present[2], 1);
  EXPECT_EQ(t.present[3], 0);
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(t.mates[k], t.team[k + 2]);
  // train.team_frame = own: each teammate's entry is its own move, on the seeker's scale.
  cfg.team_frame = TeamFrame::Own;
  const SampleTargets own = make_targets(r, 3, 1, cfg);
  EXPECT_FLOAT_EQ(own.team[0], 2 * 5);  // the seeker's own pair as before
  EXPECT_FLOAT_EQ(own.team[2], 1 * 5);  // seeker 0: 1 m per step, from x 3 to 8
  EXPECT_FLOAT_EQ(own.team[3], 0);
  EXPECT_FLOAT_EQ(own.team[4], 3 * 5);  // seeker 2: 3 m per step
  EXPECT_FLOAT_EQ(own.team[6], -30);
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(own.mates[k], own.team[k + 2]);
}

// The paper's robots: the unit direction to the position horizon_long ahead, acted
// on as a waypoint direction_step along it.
TEST(Targets, DirectionTargetsAreUnitVectorsFollowedHalfAMetre) {
  EpisodeRecord r = hand_made_episode(20);
  TrainConfig cfg;
  cfg.targets = Targets::Direction;
  cfg.horizon_long = 15;
  const SampleTargets t = make_targets(r, 3, 1, cfg);  // seeker 1 moves +x at 2 m per step
  EXPECT_FLOAT_EQ(t.own_long[0], 1);
  EXPECT_FLOAT_EQ(t.own_long[1], 0);
  EXPECT_FLOAT_EQ(t.own_il[0], 1);
  // Team directions: every present seeker moves +x; padding stays the sentinel.
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(t.team[2 * k], 1) << k;
  EXPECT_FLOAT_EQ(t.team[6], -30);
  // A diagonal move gives a unit vector at 45 degrees; standing still gives (0, 0).
  for (int u = 0; u <= 20; ++u) {
    float* p = &r.seekers_pose[(static_cast<size_t>(u) * 3 + 0) * 3];
    p[0] = float(u), p[1] = float(u);
    float* q = &r.seekers_pose[(static_cast<size_t>(u) * 3 + 2) * 3];
    q[0] = 5.f, q[1] = 5.f;
  }
  const SampleTargets diagonal = make_targets(r, 2, 0, cfg);
  EXPECT_NEAR(diagonal.own_long[0], std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(diagonal.own_long[1], std::sqrt(0.5), 1e-6);
  const SampleTargets still = make_targets(r, 2, 2, cfg);
  EXPECT_FLOAT_EQ(still.own_long[0], 0);
  EXPECT_FLOAT_EQ(still.own_long[1], 0);
  // Acting: the output's direction (not its length) from the seeker, 0.5 m out.
  const Vec2 at(1.0, -2.0);
  const Vec2 w = waypoint_of(Vec2(0.0, 3.0), at, Targets::Direction, 0.5);
  EXPECT_NEAR(w.x(), 1.0, 1e-12);
  EXPECT_NEAR(w.y(), -1.5, 1e-12);
  EXPECT_EQ(waypoint_of(Vec2(0, 0), at, Targets::Direction, 0.5), at);
  EXPECT_EQ(waypoint_of(Vec2(3, 4), at, Targets::Relative, 0.5), Vec2(4, 2));
  EXPECT_EQ(waypoint_of(Vec2(3, 4), at, Targets::World, 0.5), Vec2(3, 4));
}

TEST(Targets, RolloutLabelsReplaceTheRecordedFuture) {
  EpisodeRecord r = hand_made_episode(20);
  r.rollout_horizons = {1, 5};
  // Rollout position k of seeker s at step t: (100 + t, s * 10 + k).
  for (int t = 0; t < 20; ++t)
    for (int s = 0; s < 3; ++s)
      for (int k = 0; k < 2; ++k)
        for (float v : {float(100 + t), float(s * 10 + k)}) r.rollout.push_back(v);
  const TrainConfig cfg;
  const SampleTargets t = make_targets(r, 3, 1, cfg);
  EXPECT_FLOAT_EQ(t.own_il[0], 103);
  EXPECT_FLOAT_EQ(t.own_il[1], 10);
  EXPECT_FLOAT_EQ(t.own_long[1], 11);
  EXPECT_FLOAT_EQ(t.team[1], 11);  // itself first
  EXPECT_FLOAT_EQ(t.team[3], 1);   // seeker 0 (10 m) before seeker 2 (10 m): stable order
  EXPECT_FLOAT_EQ(t.team[5], 21);
  // The last step has a label too (the rollout covers it).
  EXPECT_FLOAT_EQ(make_targets(r, 19, 0, cfg).own_long[0], 119);
  TrainConfig other;
  other.horizon_long = 4;
  EXPECT_THROW(make_targets(r, 3, 1, other), std::invalid_argument);
}

TEST(Training, CosineScheduleFallsFromTheRateToZero) {
  TrainConfig t;
  EXPECT_DOUBLE_EQ(scheduled_lr(t, 50, 100), t.lr);
  t.lr_schedule = LrSchedule::Cosine;
  EXPECT_DOUBLE_EQ(scheduled_lr(t, 0, 100), t.lr);
  EXPECT_NEAR(scheduled_lr(t, 50, 100), t.lr / 2, 1e-12);
  EXPECT_NEAR(scheduled_lr(t, 100, 100), 0.0, 1e-12);
}

TEST(Loss, MaskingLeavesPaddedTeamPairsOut) {
  // Seeker 1 of a 3-seeker episode: team pairs 0-2 are real, pair 3 is padding.
  SampleSet set;
  set.targets.push_back(make_targets(hand_made_episode(20), 3, 1, TrainConfig{}));
  const std::vector<size_t> idx{0};
  torch::Tensor pred = gather_targets(set, idx, Target::Team).clone();
  pred[0][6] = pred[0][7] = 0.f;  // wrong only on the padded pair: 30 m off in x and y
  const SquaredError plain = squared_error(pred, set, idx, Target::Team, false);
  const SquaredError masked = squared_error(pred, set, idx, Target::Team, true);
  EXPECT_FLOAT_EQ(plain.sum.item<float>(), 2 * 30.f * 30.f);
  EXPECT_EQ(plain.count, 8);
  EXPECT_FLOAT_EQ(masked.sum.item<float>(), 0.f);
  EXPECT_EQ(masked.count, 6);
  // The teammates-only variant drops the own pair: two real pairs remain.
  torch::Tensor mates = gather_targets(set, idx, Target::Mates).clone();
  mates[0][0] += 2.f;  // 2 m off on a real teammate
  EXPECT_EQ(squared_error(mates, set, idx, Target::Mates, true).count, 4);
  EXPECT_FLOAT_EQ(mean_squared_error(mates, set, idx, Target::Mates, true).item<float>(), 4.f / 4);
  // Own-position targets are never masked.
  EXPECT_EQ(squared_error(torch::zeros({1, 2}), set, idx, Target::OwnLong, true).count, 2);
  // train.team_own_weight scales the own pair of team targets, errors and count alike.
  torch::Tensor own_off = gather_targets(set, idx, Target::Team).clone();
  own_off[0][0] += 1.f;  // 1 m off on its own x
  const SquaredError weighted = squared_error(own_off, set, idx, Target::Team, true, 4.0);
  EXPECT_FLOAT_EQ(weighted.sum.item<float>(), 4.f);
  EXPECT_EQ(weighted.count, 6 + 2 * 3);
  EXPECT_FLOAT_EQ(squared_error(own_off, set, idx, Target::Team, false, 4.0).sum.item<float>(), 4.f);
}

TEST(Network, ShapesOfEveryMethod) {
  torch::manual_seed(0);
  const torch::Tensor x = torch::rand({3, 20, 32, 32});
  PolicyNet team(NetKind::Single, 20, 8), pen(NetKind::PeN, 20, 2), peh(NetKind::PeH, 20, 2);
  team->eval(), pen->eval(), peh->eval();
  EXPECT_EQ(team->forward(x).sizes(), (std::vector<int64_t>{3, 8}));
  EXPECT_EQ(team->features(x).size(1), 512);
  EXPECT_EQ(pen->forward(x).sizes(), (std::vector<int64_t>{3, 2}));
  EXPECT_EQ(pen->features(x).size(1), 518);  // B's 512 image features + A's 6 predictions
  EXPECT_EQ(peh->forward(x).sizes(), (std::vector<int64_t>{3, 2}));
  EXPECT_EQ(peh->features(x).size(1), 1024);
  EXPECT_EQ(pen->pen_head->pred->weight.sizes(), (std::vector<int64_t>{128, 6}));
  EXPECT_EQ(peh->head->fc1->weight.sizes(), (std::vector<int64_t>{256, 1024}));
  EXPECT_EQ(team->encoder->conv1->weight.sizes(), (std::vector<int64_t>{64, 20, 7, 7}));
}

// Inference's dense small convolutions compute what oneDNN's do, only in eval mode
// and only while the weights are the ones they were built from.
TEST(Network, DenseSmallConvolutionsMatchTheKernelsAndStepAsideWhenStale) {
  torch::manual_seed(11);
  PolicyNet net(NetKind::PeH, 20, 2);
  for (auto& buffer : net->named_buffers())
    if (buffer.key().find("running_mean") != std::string::npos) buffer.value().normal_(0.0, 0.1);
  to_channels_last(*net);
  net->eval();
  const torch::Tensor x = torch::rand({6, 20, 32, 32}).contiguous(torch::MemoryFormat::ChannelsLast);
  torch::NoGradGuard no_grad;
  const torch::Tensor kernels = net->forward(x);
  const torch::Tensor wide = torch::rand({2, 20, 64, 64}).contiguous(torch::MemoryFormat::ChannelsLast);
  const torch::Tensor wide_kernels = net->forward(wide);
  // At 32 x 32: layer3 sees 4 then 2 pixels (3 convolutions at 2 x 2), layer4 2 then 1 (5), per encoder.
  EXPECT_EQ(net->prepare_small_inputs(32), 16);
  const torch::Tensor dense = net->forward(x);
  EXPECT_TRUE(torch::allclose(dense, kernels, 1e-4, 1e-5)) << (dense - kernels).abs().max().item<float>();
  // The matrix, bit for bit, is every in-bounds tap's [C, O] slice summed into zeros
  // (how builds before the gathered form made it: their outputs replay exactly).
  for (const auto& [block, conv, dense_conv, in] :
       {std::tuple{0, net->encoder->layer4[0]->as<BasicBlock>()->conv1.get(),
                   &net->encoder->layer4[0]->as<BasicBlock>()->dense1, int64_t{2}},
        std::tuple{1, net->encoder->layer4[1]->as<BasicBlock>()->conv2.get(),
                   &net->encoder->layer4[1]->as<BasicBlock>()->dense2, int64_t{1}},
        std::tuple{2, net->encoder->layer3[1]->as<BasicBlock>()->conv1.get(),
                   &net->encoder->layer3[1]->as<BasicBlock>()->dense1, int64_t{2}}}) {
    const torch::Tensor w = conv->weight.detach();
    const int64_t C = w.size(1), O = w.size(0), s = conv->options.stride()->at(0), out = conv_output_size(*conv, in);
    torch::Tensor summed = torch::zeros({in * in * C, out * out * O});
    for (int64_t oh = 0; oh < out; ++oh)
      for (int64_t ow = 0; ow < out; ++ow)
        for (int64_t i = 0; i < 3; ++i)
          for (int64_t j = 0; j < 3; ++j) {
            const int64_t h = oh * s - 1 + i, v = ow * s - 1 + j;
            if (h < 0 || h >= in || v < 0 || v >= in) continue;
            summed.narrow(0, (h * in + v) * C, C).narrow(1, (oh * out + ow) * O, O).add_(w.select(3, j).select(2, i).t());
          }
    EXPECT_TRUE(torch::equal(dense_conv->matrix, summed)) << "convolution " << block;
  }
  // Another input size: the matrices do not fit it, the kernels run (same bytes).
  EXPECT_TRUE(torch::equal(net->forward(wide), wide_kernels));
  // Weights changed in place after the matrices were built: they are not used.
  auto& last = net->encoder->layer4[1]->as<BasicBlock>()->conv2->weight;
  last.add_(0.05);
  ASSERT_TRUE(net->encoder->layer4[1]->as<BasicBlock>()->dense2.matrix.defined());
  const torch::Tensor changed = net->forward(x);
  EXPECT_FALSE(torch::allclose(changed, dense, 1e-4, 1e-5));
  EXPECT_EQ(net->prepare_small_inputs(32), 16);
  EXPECT_TRUE(torch::allclose(net->forward(x), changed, 1e-4, 1e-5));
  // Training mode never takes them.
  net->train();
  EXPECT_FALSE(net->encoder->layer4[1]->as<BasicBlock>()->dense2.usable(
      *net->encoder->layer4[1]->as<BasicBlock>()->conv2, torch::rand({2, 512, 1, 1}), true));
}

// Training's dense small convolutions (gathered from the weights at each pass) give
// the kernels' outputs and gradients, in channels-last and standard layouts, with
// and without tap-less pairs (layer4's stride-2 1 x 1 shortcut at 32 x 32), and keep
// doing so after the weights move. Gradients are compared in double precision:
// in float the BatchNorms over 6 samples of 1 x 1 pixels amplify the last bits.
TEST(Network, DenseTrainingMatchesTheKernelsGradientsAndFollowsTheWeights) {
  for (const bool channels_last : {true, false}) {
    torch::manual_seed(12);
    PolicyNet kernels(NetKind::Single, 20, 2), dense(NetKind::Single, 20, 2);
    copy_parameters(*dense, *kernels);
    kernels->to(torch::kFloat64);
    dense->to(torch::kFloat64);
    if (channels_last) {
      to_channels_last(*kernels);
      to_channels_last(*dense);
    }
    // 32 x 32: layer3's three 2 x 2 convolutions and all five of layer4.
    EXPECT_EQ(dense->prepare_small_training(32), 8);
    EXPECT_TRUE(dense->encoder->layer4[0]->as<BasicBlock>()->dense_down.gaps);
    EXPECT_FALSE(dense->encoder->layer4[1]->as<BasicBlock>()->dense1.gaps);
    kernels->train();
    dense->train();
    torch::optim::SGD step(dense->parameters(), torch::optim::SGDOptions(0.05));
    torch::optim::SGD step_k(kernels->parameters(), torch::optim::SGDOptions(0.05));
    for (int round = 0; round < 2; ++round) {
      torch::Tensor x = torch::rand({6, 20, 32, 32}, torch::kFloat64);
      if (channels_last) x = x.contiguous(torch::MemoryFormat::ChannelsLast);
      const torch::Tensor target = torch::randn({6, 2}, torch::kFloat64);
      const torch::Tensor yk = kernels->forward(x), yd = dense->forward(x);
      EXPECT_TRUE(torch::allclose(yd, yk, 1e-9, 1e-10)) << (yd - yk).abs().max().item<double>();
      step.zero_grad();
      step_k.zero_grad();
      torch::mse_loss(yk, target).backward();
      torch::mse_loss(yd, target).backward();
      const auto pk = kernels->named_parameters(), pd = dense->named_parameters();
      for (const auto& item : pk) {
        const torch::Tensor &gk = item.value().grad(), &gd = pd[item.key()].grad();
        const double scale = gk.abs().max().item<double>() + 1e-30;
        EXPECT_LT((gd - gk).abs().max().item<double>() / scale, 1e-8) << item.key();
      }
      step.step();
      step_k.step();
    }
  }
  // In float, training mode takes the dense path (other roundings, close values).
  torch::manual_seed(13);
  PolicyNet kernels(NetKind::Single, 20, 2), dense(NetKind::Single, 20, 2);
  copy_parameters(*dense, *kernels);
  to_channels_last(*kernels);
  to_channels_last(*dense);
  dense->prepare_small_training(32);
  const torch::Tensor x = torch::rand({16, 20, 32, 32}).contiguous(torch::MemoryFormat::ChannelsLast);
  const torch::Tensor yk = kernels->forward(x), yd = dense->forward(x);
  EXPECT_TRUE(torch::allclose(yd, yk, 1e-3, 1e-4)) << (yd - yk).abs().max().item<float>();
  EXPECT_FALSE(torch::equal(yd, yk));
  // At 40 x 40 (and 64 x 64) only layer4's three 2 x 2 convolutions; 128 x 128 has none.
  PolicyNet at40(NetKind::Single, 20, 2);
  EXPECT_EQ(at40->prepare_small_training(40), 3);
  EXPECT_EQ(at40->prepare_small_training(128), 0);
}

// train.precision = bf16: the forward pass under CPU autocast (the dense small
// convolutions cast as oneDNN's are), weights and their gradients in fp32, the
// result near fp32's; the autocast scope restores the thread's state.
TEST(Network, Bf16TrainingStepsNearFp32WithFp32WeightsAndGradients) {
  torch::manual_seed(21);
  PolicyNet fp32(NetKind::Single, 20, 2), bf16(NetKind::Single, 20, 2), kernels(NetKind::Single, 20, 2);
  copy_parameters(*bf16, *fp32);
  copy_parameters(*kernels, *fp32);
  for (PolicyNet* n : {&fp32, &bf16, &kernels}) {
    to_channels_last(**n);
    (*n)->train();
  }
  EXPECT_EQ(bf16->prepare_small_training(32), 8);
  const torch::Tensor x = torch::rand({16, 20, 32, 32}).contiguous(torch::MemoryFormat::ChannelsLast);
  const torch::Tensor target = torch::randn({16, 2});
  const torch::Tensor y32 = fp32->forward(x);
  torch::Tensor y16, yk;
  {
    const TrainAutocast autocast(true);
    EXPECT_TRUE(at::autocast::is_cpu_enabled());
    y16 = bf16->forward(x);
    yk = kernels->forward(x);
  }
  EXPECT_FALSE(at::autocast::is_cpu_enabled());
  EXPECT_EQ(y16.scalar_type(), torch::kBFloat16);
  // The dense path in bf16 against oneDNN's bf16 kernels, and both against fp32.
  const double scale = y32.abs().max().item<double>();
  EXPECT_LT((as_fp32(y16) - as_fp32(yk)).abs().max().item<double>() / scale, 0.1);
  EXPECT_LT((as_fp32(y16) - y32).abs().max().item<double>() / scale, 0.1);
  EXPECT_FALSE(torch::equal(as_fp32(y16), y32));
  torch::mse_loss(y32, target).backward();
  torch::mse_loss(as_fp32(y16), target).backward();
  torch::mse_loss(as_fp32(yk), target).backward();
  const auto p32 = fp32->named_parameters(), p16 = bf16->named_parameters(), pk = kernels->named_parameters();
  auto cosine = [](const torch::Tensor& a, const torch::Tensor& b) {
    return (a.flatten().dot(b.flatten()) / (a.norm() * b.norm() + 1e-30)).item<double>();
  };
  double dense_sum = 0, kernels_sum = 0;
  for (const auto& item : p32) {
    const torch::Tensor &g32 = item.value().grad(), &g16 = p16[item.key()].grad(), &gk = pk[item.key()].grad();
    ASSERT_TRUE(g16.defined()) << item.key();
    EXPECT_EQ(p16[item.key()].scalar_type(), torch::kFloat32) << item.key();
    EXPECT_EQ(g16.scalar_type(), torch::kFloat32) << item.key();
    // fp32's direction, as near it as oneDNN's bf16 kernels come (bf16 keeps about 3
    // significant digits per product; this untrained network's gradients are small).
    const double dense = cosine(g16, g32), direct = cosine(gk, g32);
    EXPECT_GT(dense, 0.75) << item.key();
    EXPECT_GT(dense, direct - 0.02) << item.key();
    dense_sum += dense;
    kernels_sum += direct;
  }
  EXPECT_GT(dense_sum / p32.size(), 0.85);
  EXPECT_NEAR(dense_sum, kernels_sum, 0.01 * p32.size());
}

TEST(Network, LossFallsWhenOverfittingATinyBatch) {
  torch::manual_seed(1);
  PolicyNet net(NetKind::Single, 20, 2);
  const torch::Tensor x = torch::rand({8, 20, 24, 24}), y = torch::randn({8, 2}) * 5;
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(1e-3));
  double first = 0, last = 0;
  for (int i = 0; i < 40; ++i) {
    const torch::Tensor loss = torch::mse_loss(net->forward(x), y);
    if (i == 0) first = loss.item<double>();
    last = loss.item<double>();
    opt.zero_grad();
    loss.backward();
    opt.step();
  }
  EXPECT_LT(last, 0.2 * first) << first << " -> " << last;
}

TEST(Checkpoint, RoundTripsToIdenticalOutputs) {
  torch::manual_seed(2);
  PolicyNet net(NetKind::PeH, 20, 2);
  net->eval();
  const torch::Tensor x = torch::rand({2, 20, 32, 32});
  CheckpointMeta meta;
  meta.method = "pe-h";
  meta.stage = "pe-h-head";
  meta.kind = NetKind::PeH;
  meta.size = 32;
  const std::string path = scratch("roundtrip.pt");
  save_checkpoint(path, net, meta);
  CheckpointMeta back_meta;
  PolicyNet back = load_checkpoint(path, &back_meta);
  back->eval();
  EXPECT_TRUE(torch::equal(net->forward(x), back->forward(x)));
  EXPECT_EQ(back_meta.method, "pe-h");
  EXPECT_EQ(back_meta.size, 32);
}

TEST(Checkpoint, MismatchedInputSpecIsAClearError) {
  PolicyNet net(NetKind::Single, 20, 2);
  const std::string path = save_il_long_32(net, "spec.pt");
  Config cfg;  // observation.size 156
  try {
    LearnedPolicy::load(path, cfg);
    FAIL();
  } catch (const TrainError& e) {
    EXPECT_NE(std::string(e.what()).find("trained on 5 frames of 32x32"), std::string::npos) << e.what();
  }
  cfg.observation.size = 32;
  EXPECT_NO_THROW(LearnedPolicy::load(path, cfg));
  std::ofstream(scratch("junk.pt")) << "junk";
  EXPECT_THROW(LearnedPolicy::load(scratch("junk.pt"), cfg), TrainError);
}

// A forged header (a checkpoint's JSON edited) is refused before any network is built.
TEST(Checkpoint, ForgedHeadersAreRefusedBeforeAllocating) {
  PolicyNet net(NetKind::Single, 20, 2);
  CheckpointMeta meta;
  meta.kind = NetKind::Single;
  meta.outputs = 2;
  meta.frames = 5;
  meta.size = 32;
  meta.channels = 20;
  EXPECT_NO_THROW(CheckpointMeta::from_json(meta.to_json()));
  // Direction policies keep their step; other headers do not carry one.
  EXPECT_FALSE(meta.to_json().contains("direction_step"));
  CheckpointMeta direction = meta;
  direction.targets = Targets::Direction;
  direction.direction_step = 0.25;
  EXPECT_DOUBLE_EQ(CheckpointMeta::from_json(direction.to_json()).direction_step, 0.25);
  nlohmann::json bad_step = direction.to_json();
  bad_step["direction_step"] = -1.0;
  EXPECT_THROW(CheckpointMeta::from_json(bad_step), TrainError);
  for (const auto& [key, value] : std::vector<std::pair<std::string, long>>{
           {"channels", 2000000000}, {"size", 100000}, {"outputs", 0}, {"frames", -1}}) {
    nlohmann::json j = meta.to_json();
    j[key] = value;
    EXPECT_THROW(CheckpointMeta::from_json(j), TrainError) << key;
  }
}

// bf16 acting must engage (targets differ from fp32), stay close (well under the
// map's 0.91 m pixel at 32 x 32), and leave the thread's autocast state as it was.
TEST(Policy, Bf16ActsCloseToFp32AndFp32MatchesTheNetwork) {
  torch::manual_seed(5);
  PolicyNet net(NetKind::Single, 20, 2);
  net->eval();
  const std::string path = save_il_long_32(net, "precision.pt");
  const int n = 8;
  const torch::Tensor pixels = torch::randint(0, 256, {n, 20, 32, 32}, torch::kUInt8);
  const std::vector<Vec2> at(n, Vec2(1.0, -2.0));
  Config cfg;
  cfg.observation.size = 32;
  const auto exact = LearnedPolicy::load(path, cfg)->predict(pixels.data_ptr<uint8_t>(), at);
  cfg.eval.small_convs = SmallConvs::Kernels;
  const auto kernels = LearnedPolicy::load(path, cfg)->predict(pixels.data_ptr<uint8_t>(), at);
  cfg.eval.small_convs = SmallConvs::Dense;
  cfg.eval.precision = ActPrecision::Bf16;
  const auto fast = LearnedPolicy::load(path, cfg)->predict(pixels.data_ptr<uint8_t>(), at);
  torch::NoGradGuard no_grad;
  const torch::Tensor direct = net->forward(pixels.to(torch::kFloat32).div(255.0f));
  double max_gap = 0.0;
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(exact[i].x(), direct[i][0].item<float>(), 1e-4);
    EXPECT_NEAR(exact[i].y(), direct[i][1].item<float>(), 1e-4);
    EXPECT_NEAR(kernels[i].x(), direct[i][0].item<float>(), 1e-4);
    EXPECT_NEAR(kernels[i].y(), direct[i][1].item<float>(), 1e-4);
    max_gap = std::max(max_gap, (fast[i] - exact[i]).norm());
  }
  EXPECT_GT(max_gap, 0.0);
  EXPECT_LT(max_gap, 0.05);
  EXPECT_FALSE(at::autocast::is_cpu_enabled());
}

// int8 must engage (features differ from fp32's) and stay close to them: the
// trunk's folding, scales and in-place shortcuts wrong in any block would put its
// features far off (a relative error of order 1).
TEST(Int8, EncoderFeaturesFollowFp32) {
  if (!int8_built()) GTEST_SKIP() << "no oneDNN in this build";
  torch::manual_seed(7);
  PolicyNet net(NetKind::Single, 20, 2);
  // BatchNorm statistics other than the initial ones, so that folding matters.
  for (auto& m : net->modules(false))
    if (auto* bn = m->as<SyncBatchNorm2d>()) {
      bn->running_mean.uniform_(-0.1, 0.1);
      bn->running_var.uniform_(0.5, 2.0);
      bn->weight.data().uniform_(0.5, 1.5);
      bn->bias.data().uniform_(-0.1, 0.1);
    }
  net->eval();
  for (int size : {32, 48}) {
    const torch::Tensor calibration = torch::randint(0, 256, {64, 20, size, size}, torch::kUInt8);
    const torch::Tensor pixels = torch::randint(0, 256, {37, 20, size, size}, torch::kUInt8);
    Int8Encoder int8(*net->encoder, 20, size, calibration.data_ptr<uint8_t>(), 64);
    const torch::Tensor got = int8.forward(pixels.data_ptr<uint8_t>(), 37);
    torch::NoGradGuard no_grad;
    const torch::Tensor want = net->encoder->forward(pixels.to(torch::kFloat32).div(255.0f));
    const double error = ((got - want).norm() / want.norm()).item<double>();
    EXPECT_GT(error, 0.0) << size;
    EXPECT_LT(error, 0.1) << size;
    // Batches over 128 run in pieces; each sample's features do not depend on its batch.
    const torch::Tensor many = torch::cat({pixels, pixels, pixels, pixels}, 0);
    const torch::Tensor again = int8.forward(many.data_ptr<uint8_t>(), 148);
    EXPECT_TRUE(torch::equal(again.slice(0, 111, 148), got)) << size;
  }
}

TEST(Int8, PolicyNeedsCalibrationDataAndActsNearFp32) {
  if (!int8_built()) GTEST_SKIP() << "no oneDNN in this build";
  torch::manual_seed(5);
  PolicyNet net(NetKind::Single, 20, 2);
  net->eval();
  const std::string path = save_il_long_32(net, "int8.pt");
  Config cfg;
  cfg.observation.size = 32;
  cfg.eval.precision = ActPrecision::Int8;
  // A bare checkpoint names no D_heuristic: one line saying which key to set.
  try {
    LearnedPolicy::load(path, cfg);
    ADD_FAILURE() << "int8 without calibration data loaded";
  } catch (const TrainError& e) {
    EXPECT_NE(std::string(e.what()).find("eval.calibration"), std::string::npos) << e.what();
  }
  cfg.sim.time.episode_seconds = 12;
  cfg.collect.settings = "3v3";
  cfg.collect.episodes = 2;
  const std::string data = scratch("int8_calibration.h5");
  collect(cfg, data, false);
  cfg.eval.calibration = data;
  cfg.eval.calibration_samples = 64;
  const int n = 8;
  const torch::Tensor pixels = torch::randint(0, 256, {n, 20, 32, 32}, torch::kUInt8);
  const std::vector<Vec2> at(n, Vec2(1.0, -2.0));
  const auto coarse = LearnedPolicy::load(path, cfg)->predict(pixels.data_ptr<uint8_t>(), at);
  cfg.eval.precision = ActPrecision::Fp32;
  const auto exact = LearnedPolicy::load(path, cfg)->predict(pixels.data_ptr<uint8_t>(), at);
  double max_gap = 0.0;
  for (int i = 0; i < n; ++i) max_gap = std::max(max_gap, (coarse[i] - exact[i]).norm());
  EXPECT_GT(max_gap, 0.0);
  EXPECT_LT(max_gap, 0.5);
}

// A run's int8 calibration kept beside its checkpoint: the run plays int8 without
// the data it was measured on, with the same outputs; a checkpoint with other bytes
// does not take another's calibration.
TEST(Int8, AKeptCalibrationPlaysWithoutItsDataTheSameOutputs) {
  if (!int8_built()) GTEST_SKIP() << "no oneDNN in this build";
  torch::manual_seed(6);
  PolicyNet net(NetKind::Single, 20, 2);
  net->eval();
  const std::string run = scratch("int8_run");
  std::filesystem::create_directories(run);
  CheckpointMeta meta;
  meta.method = meta.stage = "il-long";
  meta.size = 32;
  save_checkpoint(run + "/policy.pt", net, meta);
  Config cfg;
  cfg.observation.size = 32;
  cfg.sim.time.episode_seconds = 12;
  cfg.collect.settings = "3v3";
  cfg.collect.episodes = 2;
  cfg.eval.calibration = scratch("int8_kept.h5");
  cfg.eval.calibration_samples = 64;
  collect(cfg, cfg.eval.calibration, false);
  cfg.eval.precision = ActPrecision::Int8;
  const torch::Tensor pixels = torch::randint(0, 256, {8, 20, 32, 32}, torch::kUInt8);
  const std::vector<Vec2> at(8, Vec2(0.5, 1.5));
  const auto measured = LearnedPolicy::load(run, cfg)->predict(pixels.data_ptr<uint8_t>(), at);
  ASSERT_EQ(write_int8_calibrations(run, cfg).size(), 1u);
  // The data gone: the kept ranges, the same outputs to the bit.
  std::filesystem::remove(cfg.eval.calibration);
  cfg.eval.calibration.clear();
  const auto kept = LearnedPolicy::load(run, cfg)->predict(pixels.data_ptr<uint8_t>(), at);
  for (size_t i = 0; i < at.size(); ++i) EXPECT_EQ(kept[i], measured[i]) << i;
  // Retrained (other bytes): its calibration is not this checkpoint's.
  torch::manual_seed(7);
  PolicyNet other(NetKind::Single, 20, 2);
  save_checkpoint(run + "/policy.pt", other, meta);
  EXPECT_THROW(LearnedPolicy::load(run, cfg), TrainError);
}

TEST(Training, FineTuningChangesTheHeadOnly) {
  Config cfg;
  cfg.sim.time.episode_seconds = 12;
  cfg.observation.size = 32;
  cfg.collect.settings = "3v3";
  cfg.collect.episodes = 2;
  cfg.train.epochs = 1;
  cfg.train.finetune_epochs = 2;
  cfg.train.batch = 16;
  cfg.train.subset = 0.5;
  cfg.train.keep_epochs = true;
  cfg.guide.operator_kind = OperatorKind::Scripted;
  cfg.guide.episodes = 2;
  cfg.guide.setting = {3, 3};
  const std::string heuristic = scratch("ft_h.h5"), human = scratch("ft_g.h5");
  collect(cfg, heuristic, false);
  record_guidance(cfg, human, false);
  TrainRequest req;
  req.cfg = cfg;
  req.cfg.train.method = Method::IlLongFt;
  req.heuristic = {heuristic};
  req.human = {human};
  req.out = scratch("run_ft");
  train(req);
  PolicyNet before = load_checkpoint(req.out + "/stages/il-long/best.pt");
  PolicyNet after = load_checkpoint(req.out + "/policy.pt");
  auto a = after->named_parameters(), b = before->named_parameters();
  bool head_changed = false;
  for (const auto& p : a) {
    const bool same = torch::equal(p.value(), b[p.key()]);
    if (p.key().rfind("encoder.", 0) == 0) EXPECT_TRUE(same) << p.key();
    if (p.key().rfind("head.", 0) == 0) head_changed |= !same;
  }
  EXPECT_TRUE(head_changed);
  auto ab = after->named_buffers(), bb = before->named_buffers();
  for (const auto& p : ab) EXPECT_TRUE(torch::equal(p.value(), bb[p.key()])) << p.key();  // BN statistics too

  // Where it stops: fit on the fine-tuning set, each kept epoch, and the probe on the
  // frozen features (here the fine-tuning set is also the held-out one).
  const GuidanceReport g = analyze_guidance({req.out + "/stages/il-long/best.pt", req.out, {human}, {human}, req.out}, cfg);
  EXPECT_GT(g.fit_samples, 0);
  EXPECT_LE(g.fit_samples, g.human_samples);  // the run's training episodes only
  ASSERT_EQ(g.course.size(), 2u);
  EXPECT_EQ(g.course[0].epoch, 0);
  EXPECT_EQ(g.course[1].epoch, 1);
  EXPECT_EQ(g.probe.features, 512);
  // A least-squares fit reproduces its own targets better than a coin (1/4 within 45 deg).
  EXPECT_GT(g.probe.fit_within_45deg, 0.4);
  EXPECT_NE(g.fit_before.error_m, g.fit_after.error_m);
  // A finished run refuses to be overwritten without --resume.
  EXPECT_THROW(train(req), TrainError);

  // --from: the D_heuristic stage is reused, but fine-tuning with other settings is
  // trained again; with the same config it is reused too.
  auto done_note = [](const std::string& run, const std::string& stage) {
    std::ifstream in(run + "/stages/" + stage + "/done");
    std::string word;
    in >> word;
    return word;
  };
  // The same request trained again from req's run into NAME, with `change` applied.
  auto trained_from_req = [&](const std::string& name, const std::function<void(TrainRequest&)>& change) {
    TrainRequest r = req;
    r.from = {req.out};
    r.out = scratch(name);
    change(r);
    train(r);
    return r;
  };
  const TrainRequest other = trained_from_req("run_ft_other", [](TrainRequest& r) { r.cfg.train.finetune_epochs = 1; });
  EXPECT_EQ(done_note(other.out, "il-long"), "from");
  EXPECT_NE(done_note(other.out, "ft"), "from");
  const TrainRequest same = trained_from_req("run_ft_same", [](TrainRequest&) {});
  EXPECT_EQ(done_note(same.out, "ft"), "from");
  // The same config on another D_human (another operator's) fine-tunes again.
  fs::copy_file(human, scratch("ft_g2.h5"), fs::copy_options::overwrite_existing);
  const TrainRequest other_human =
      trained_from_req("run_ft_other_human", [](TrainRequest& r) { r.human = {scratch("ft_g2.h5")}; });
  EXPECT_EQ(done_note(other_human.out, "il-long"), "from");
  EXPECT_NE(done_note(other_human.out, "ft"), "from");
  // A D_heuristic stage trained with other settings that shape it is trained again.
  TrainRequest longer = other;
  longer.cfg.train.epochs = 2;
  longer.out = scratch("run_ft_longer");
  train(longer);
  EXPECT_NE(done_note(longer.out, "il-long"), "from");

  // train.finetune_encoder: layer4 moves the encoder's top block and nothing below
  // it, all moves the first convolution too; BatchNorm statistics stay as trained.
  const TrainRequest top =
      trained_from_req("run_ft_layer4", [](TrainRequest& r) { r.cfg.train.finetune_encoder = FinetuneEncoder::Layer4; });
  EXPECT_EQ(done_note(top.out, "il-long"), "from");
  PolicyNet top_net = load_checkpoint(top.out + "/policy.pt");
  bool layer4_changed = false;
  for (const auto& p : top_net->named_parameters()) {
    const bool same = torch::equal(p.value(), b[p.key()]);
    if (p.key().rfind("encoder.layer4.", 0) == 0)
      layer4_changed |= !same;
    else if (p.key().rfind("encoder.", 0) == 0)
      EXPECT_TRUE(same) << p.key();
  }
  EXPECT_TRUE(layer4_changed);
  for (const auto& p : top_net->named_buffers()) EXPECT_TRUE(torch::equal(p.value(), bb[p.key()])) << p.key();
  const TrainRequest whole =
      trained_from_req("run_ft_all", [](TrainRequest& r) { r.cfg.train.finetune_encoder = FinetuneEncoder::All; });
  PolicyNet whole_net = load_checkpoint(whole.out + "/policy.pt");
  EXPECT_FALSE(torch::equal(whole_net->named_parameters()["encoder.conv1.weight"], b["encoder.conv1.weight"]));

  // train.human_share: the human-controlled half weighted alone fits another head.
  const TrainRequest human_only =
      trained_from_req("run_ft_human_only", [](TrainRequest& r) { r.cfg.train.human_share = 1.0; });
  EXPECT_NE(done_note(human_only.out, "ft"), "from");
  PolicyNet human_net = load_checkpoint(human_only.out + "/policy.pt");
  EXPECT_FALSE(torch::equal(human_net->named_parameters()["head.fc3.weight"], a["head.fc3.weight"]));
}

// Eval-mode output of a checkpoint on every sample of a set, against the same
// network in train mode, whose BatchNorm layers then use that set's own statistics.
double batchnorm_gap(const std::string& checkpoint, const SampleSet& set) {
  PolicyNet net = load_checkpoint(checkpoint);
  const torch::Tensor x = to_input(set.stacks.data(), static_cast<int64_t>(set.size_n()), 20, 32, torch::kCPU);
  torch::NoGradGuard no_grad;
  net->eval();
  const torch::Tensor acting = net->forward(x);
  net->train();
  const torch::Tensor batch_stats = net->forward(x);
  return (acting - batch_stats).abs().mean().item<double>() / (batch_stats.abs().mean().item<double>() + 1e-9);
}

// train.precision: bf16 trains the same bytes twice (same config, seed and threads),
// other bytes than fp32, says so in the run folder; auto follows the CPU.
TEST(Training, Bf16IsDeterministicAndRecordedInTheRun) {
  Config cfg;
  cfg.sim.time.episode_seconds = 10;
  cfg.observation.size = 32;
  cfg.collect.settings = "2v1";
  cfg.collect.episodes = 2;
  cfg.train.epochs = 1;
  cfg.train.batch = 16;
  cfg.train.subset = 0.5;
  cfg.train.bn_recalibrate = 2;
  cfg.train.threads = 2;
  cfg.train.method = Method::IlLong;
  const std::string data = scratch("bf16_h.h5");
  collect(cfg, data, false);
  auto trained = [&](const std::string& name, const std::string& precision) {
    TrainRequest req;
    req.cfg = cfg;
    req.cfg.train.precision = parse_choice<TrainPrecision>(precision).value();
    req.heuristic = {data};
    req.out = scratch(name);
    train(req);
    return req.out;
  };
  const std::string a = trained("bf16_a", "bf16"), b = trained("bf16_b", "bf16"), f = trained("bf16_f", "fp32");
  EXPECT_EQ(read_file(a + "/policy.pt"), read_file(b + "/policy.pt"));
  EXPECT_NE(read_file(a + "/policy.pt"), read_file(f + "/policy.pt"));
  EXPECT_EQ(read_file(a + "/precision.txt").value_or(""), "bf16\n");
  EXPECT_EQ(read_file(f + "/precision.txt").value_or(""), "fp32\n");
  EXPECT_NE(read_file(a + "/log.txt").value_or("").find("precision: bf16"), std::string::npos);
  EXPECT_EQ(resolve_precision(TrainPrecision::Auto), cpu_has_bf16() ? TrainPrecision::Bf16 : TrainPrecision::Fp32);
  EXPECT_EQ(resolve_precision(TrainPrecision::Fp32), TrainPrecision::Fp32);
  // The weights stay fp32 whatever the arithmetic.
  PolicyNet net = load_checkpoint(a + "/policy.pt");
  for (const auto& p : net->parameters()) EXPECT_EQ(p.scalar_type(), torch::kFloat32);
}

TEST(Training, BatchNormStatisticsMatchTheTrainedWeights) {
  // One 12 s episode of 2v1 (120 samples) and a batch larger than that: one step
  // per epoch, and the re-estimate is over exactly the set below.
  Config cfg;
  cfg.sim.time.episode_seconds = 12;
  cfg.observation.size = 32;
  cfg.collect.settings = "2v1";
  cfg.collect.episodes = 1;
  cfg.train.epochs = 1;
  cfg.train.batch = 256;
  cfg.train.subset = 1.0;
  cfg.train.val_fraction = 0;
  const std::string data = scratch("bn_h.h5");
  collect(cfg, data, false);
  const SampleSet set = samples_from_records({DatasetReader(data).read(0)}, cfg, 1.0);
  // One run re-estimates the statistics, one keeps the running averages; the
  // weights are the same (statistics do not train).
  TrainRequest req;
  req.cfg = cfg;
  req.cfg.train.method = Method::PeN;
  req.no_finetune = true;
  req.heuristic = {data};
  req.cfg.train.bn_recalibrate = 10;
  req.out = scratch("run_bn_on");
  train(req);
  TrainRequest off = req;
  off.cfg.train.bn_recalibrate = 0;
  off.out = scratch("run_bn_off");
  train(off);
  for (const std::string stage : {"mates", "pe-n"}) {
    const double with = batchnorm_gap(req.out + "/stages/" + stage + "/best.pt", set);
    const double without = batchnorm_gap(off.out + "/stages/" + stage + "/best.pt", set);
    // Only the unbiased-variance factor n / (n - 1) is left between the two.
    EXPECT_LT(with, 0.02) << stage;
    EXPECT_GT(without, 10 * with) << stage << ": re-estimated " << with << ", running averages " << without;
  }
  // PE-N's network A is frozen in its second stage: its statistics do not move.
  PolicyNet mates = load_checkpoint(req.out + "/stages/mates/best.pt");
  PolicyNet pen = load_checkpoint(req.out + "/stages/pe-n/best.pt");
  auto a = mates->encoder->named_buffers(), b = pen->mates_encoder->named_buffers();
  for (const auto& p : a) EXPECT_TRUE(torch::equal(p.value(), b[p.key()])) << p.key();
}

// Whether two networks' encoder weights are all equal.
bool same_encoder(PolicyNet& a, PolicyNet& b) {
  auto pa = a->encoder->named_parameters(), pb = b->encoder->named_parameters();
  for (const auto& p : pa)
    if (!torch::equal(p.value(), pb[p.key()])) return false;
  return true;
}

TEST(Training, PeTHeadKeepsOrTrainsTheTeamEncoder) {
  Config cfg;
  cfg.sim.time.episode_seconds = 12;
  cfg.observation.size = 32;
  cfg.collect.settings = "2v1";
  cfg.collect.episodes = 1;
  cfg.train.epochs = 1;
  cfg.train.batch = 64;
  cfg.train.subset = 1.0;
  cfg.train.bn_recalibrate = 2;
  const std::string data = scratch("head_enc.h5");
  collect(cfg, data, false);
  TrainRequest frozen;
  frozen.cfg = cfg;
  frozen.cfg.train.method = Method::PeT;
  frozen.no_finetune = true;
  frozen.heuristic = {data};
  frozen.out = scratch("run_head_frozen");
  TrainRequest bare = frozen;  // PE-T without D_human is only run on request
  bare.no_finetune = false;
  bare.out = scratch("run_head_bare");
  EXPECT_THROW(train(bare), TrainError);
  train(frozen);
  PolicyNet team = load_checkpoint(frozen.out + "/stages/team/best.pt");
  PolicyNet head = load_checkpoint(frozen.out + "/stages/pe-t-head/best.pt");
  EXPECT_TRUE(same_encoder(team, head));  // the paper's PE-T: a new head on the frozen encoder

  // train.head_encoders=trained: the team stage is reused, the head stage is not
  // (it was made frozen), and the encoder moves away from the team network's.
  TrainRequest trained = frozen;
  trained.cfg.train.head_encoders = HeadEncoders::Trained;
  trained.from = {frozen.out};
  trained.out = scratch("run_head_trained");
  train(trained);
  std::string word;
  std::ifstream reused(trained.out + "/stages/team/done");
  reused >> word;
  EXPECT_EQ(word, "from");
  std::ifstream note(trained.out + "/stages/pe-t-head/done");
  note >> word;
  EXPECT_NE(word, "from");
  PolicyNet moved = load_checkpoint(trained.out + "/stages/pe-t-head/best.pt");
  EXPECT_FALSE(same_encoder(team, moved));

  // train.pet_head=team: the team stage is reused; the acting network is PE-N's, its
  // frozen network A the team network (its head's teammate rows), so it reads what
  // the team head predicts of the teammates.
  TrainRequest aware = frozen;
  aware.cfg.train.pet_head = PetHead::Team;
  aware.from = {frozen.out};
  aware.out = scratch("run_head_team");
  train(aware);
  std::ifstream team_note(aware.out + "/stages/team/done");
  team_note >> word;
  EXPECT_EQ(word, "from");
  PolicyNet acting = load_checkpoint(aware.out + "/policy.pt");
  ASSERT_EQ(acting->kind, NetKind::PeN);
  EXPECT_TRUE(same_encoder(team, acting));  // head_encoders frozen, as the paper's
  auto a = acting->mates_encoder->named_parameters(), t = team->encoder->named_parameters();
  for (const auto& p : t) EXPECT_TRUE(torch::equal(p.value(), a[p.key()])) << p.key();
  {
    torch::NoGradGuard no_grad;
    acting->eval();
    team->eval();
    const torch::Tensor x = torch::rand({4, 20, 32, 32});
    EXPECT_TRUE(torch::allclose(acting->mate_predictions(x), team->forward(x).slice(1, 2, 8), 1e-5, 1e-5));
    EXPECT_EQ(acting->forward(x).size(1), 2);
  }

  // train.finetune_team: fine-tuning trains network A's head (the team head's teammate
  // rows) beside the acting head; A's encoder stays the team network's. Without it A
  // is untouched. Only with pet_head=team.
  const std::string human = scratch("head_team_human.h5");
  Config guided = cfg;
  guided.guide.operator_kind = OperatorKind::Scripted;
  guided.guide.setting = {2, 1};
  guided.guide.episodes = 1;
  record_guidance(guided, human, false);
  TrainRequest plain = aware;
  plain.no_finetune = false;
  plain.human = {human};
  plain.from = {aware.out};
  plain.out = scratch("run_ft_plain");
  TrainRequest mates_too = plain;
  mates_too.cfg.train.finetune_team = true;
  mates_too.out = scratch("run_ft_team");
  train(plain);
  train(mates_too);
  PolicyNet kept = load_checkpoint(plain.out + "/policy.pt"), tuned = load_checkpoint(mates_too.out + "/policy.pt");
  EXPECT_TRUE(torch::equal(kept->mates_head->fc3->weight, acting->mates_head->fc3->weight));
  EXPECT_FALSE(torch::equal(tuned->mates_head->fc3->weight, acting->mates_head->fc3->weight));
  auto tuned_a = tuned->mates_encoder->named_parameters();
  for (const auto& p : t) EXPECT_TRUE(torch::equal(p.value(), tuned_a[p.key()])) << p.key();
  TrainRequest no_team = mates_too;
  no_team.cfg.train.pet_head = PetHead::Features;
  no_team.out = scratch("run_ft_team_bad");
  EXPECT_THROW(train(no_team), TrainError);
}

}  // namespace
}  // namespace hns

namespace hns {
namespace {

TEST(Guidance, LearnedTeammatesDriveTheSeekersTheOperatorDoesNot) {
  Config cfg;
  cfg.sim.time.episode_seconds = 10;
  cfg.observation.size = 32;
  cfg.guide.operator_kind = OperatorKind::Scripted;
  cfg.guide.setting = {3, 3};
  cfg.guide.episodes = 1;
  PolicyNet net(NetKind::Single, 20, 2);
  const std::string policy = save_il_long_32(net, "mates.pt"), out = scratch("guided_learned.h5");
  const TeamSpec team = parse_team(policy, "", {3, 3}, learned_policy_loader(cfg));
  record_guidance(cfg, out, false, policy_teammates(cfg, team));
  const EpisodeRecord r = DatasetReader(out).read(0);
  int human = 0, learned = 0, own = 0;
  for (int t = 0; t < r.num_steps; ++t) {
    int human_now = 0;
    for (int s = 0; s < 3; ++s) {
      const uint8_t c = r.controller_at(t, s);
      human += c == 1, learned += c == 2, own += c == 0;
      human_now += c == 1;
    }
    EXPECT_LE(human_now, 1);
  }
  EXPECT_GT(human, 0);
  EXPECT_GT(learned, 0);
  EXPECT_EQ(own, 0);  // every seeker is either guided or driven by the policy
}

// hns analyze guidance reads the human-controlled steps only, and one policy on
// both sides measures the same.
TEST(Analysis, GuidanceMeasuresTheHumanControlledSteps) {
  Config cfg;
  cfg.sim.time.episode_seconds = 12;
  cfg.observation.size = 32;
  cfg.guide.operator_kind = OperatorKind::Planner;
  cfg.guide.episodes = 2;
  cfg.guide.setting = {2, 1};
  const std::string human = scratch("analyze_guided.h5");
  record_guidance(cfg, human, false);
  PolicyNet net(NetKind::Single, 20, 2);
  const std::string policy = save_il_long_32(net, "analyze_policy.pt");
  const GuidanceReport r = analyze_guidance({policy, policy, {human}}, cfg);
  EXPECT_EQ(r.episodes, 2);
  EXPECT_GT(r.human_samples, 0);
  EXPECT_LT(r.human_samples, r.steps);
  EXPECT_DOUBLE_EQ(r.before.error_m, r.after.error_m);
  EXPECT_DOUBLE_EQ(r.before.within_45deg, r.after.within_45deg);
  // The same policy on both sides: no change, over the two episodes as clusters.
  EXPECT_EQ(r.agreement_change.mean, 0.0);
  EXPECT_EQ(r.agreement_change.ci95, 0.0);
  EXPECT_EQ(r.agreement_change.clusters, 2);
  EXPECT_EQ(r.before.step_agrees.size(), static_cast<size_t>(r.human_samples));
  // Where a guided seeker went follows the clicks far more often than chance (1/4).
  EXPECT_GT(r.label_within_45deg, 0.6);
  EXPECT_EQ(r.fit_samples, 0);  // no fine-tuning set given, no fit or probe
  EXPECT_TRUE(r.course.empty());
}

// The paired change's interval is clustered by episode: steps that move together within
// an episode give a wider interval than the same changes spread over independent episodes.
TEST(Analysis, PairedChangeIsClusteredByEpisode) {
  const std::vector<double> before(8, 0.0);
  const std::vector<double> after = {1, 1, 1, 1, 0, 0, 0, 0};
  const PairedChange spread = paired_change(before, after, {0, 1, 2, 3, 4, 5, 6, 7});
  const PairedChange lumped = paired_change(before, after, {0, 0, 0, 0, 1, 1, 1, 1});
  EXPECT_DOUBLE_EQ(spread.mean, 0.5);
  EXPECT_DOUBLE_EQ(lumped.mean, 0.5);
  EXPECT_EQ(spread.clusters, 8);
  EXPECT_EQ(lumped.clusters, 2);
  // Eight independent residuals of +-0.5: sqrt(8/7 * 8 * 0.25) / 8 = 0.189, times 1.96.
  EXPECT_NEAR(spread.ci95, 1.96 * std::sqrt(8.0 / 7.0 * 2.0) / 8.0, 1e-12);
  // Two clusters with residual sums of +-2: sqrt(2 * 8) / 8 = 0.5, times 1.96.
  EXPECT_NEAR(lumped.ci95, 1.96 * 0.5, 1e-12);
  EXPECT_GT(lumped.ci95, spread.ci95);
  // One episode gives no interval.
  EXPECT_TRUE(std::isinf(paired_change(before, after, std::vector<int>(8, 3)).ci95));
}

}  // namespace
}  // namespace hns
