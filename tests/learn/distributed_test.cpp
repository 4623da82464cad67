// Distributed training over c10d/Gloo: two ranks on 127.0.0.1 against one
// process, a killed rank, a rank left alone. Every rank is a real `hns train`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <thread>

#include "../scratch.hpp"
#include "../../src/learn/checkpoint.hpp"
#include "../../src/learn/distributed.hpp"
#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"

namespace fs = std::filesystem;

namespace hns {
namespace {

const std::string kHns = HNS_BINARY;
const std::string kSmoke = std::string(HNS_SOURCE_DIR) + "/configs/profiles/smoke.yaml";

// The runs hold checkpoints of 45 MB each; the folder goes when the process's tests end.
std::string scratch(const std::string& name) { return (test_scratch_folder("hns_dist_") / name).string(); }

// A port of its own per test process (two suites may run at once).
int free_port(int offset) { return 20000 + (::getpid() * 7 + offset * 101) % 20000; }

// 3 smoke episodes of 2v1, once per test binary.
const std::string& dataset() {
  static const std::string path = [] {
    const std::string out = scratch("d.h5");
    Config cfg = load_config(kSmoke, {"collect.settings=2v1", "collect.episodes=3", "collect.label=none"});
    collect(cfg, out, false);
    return out;
  }();
  return path;
}

// `hns train` of IL on the smoke profile with these extra arguments.
std::string train_command(const std::string& out, const std::string& extra) {
  return kHns + " train --config " + kSmoke + " --method il --data " + dataset() + " --out " + out +
         " --threads 1 train.subset=0.2 train.bn_recalibrate=2 " + extra;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int exit_status(int raw) { return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw); }

// W = 2 ranks with half the batch each normalise over the global batch
// (SyncBatchNorm) and sum gradients, so they step as one process with the whole
// batch does; only the order of fp32 sums differs.
TEST(Distributed, TwoRanksReachTheWeightsOfOneProcessWithTheWholeBatch) {
  const std::string single = scratch("single"), pair = scratch("pair");
  ASSERT_EQ(std::system((train_command(single, "") + " > " + scratch("single.log") + " 2>&1").c_str()), 0)
      << read_text(scratch("single.log"));
  // Rank 1 is set up as torchrun does it (environment variables), rank 0 by flags.
  const std::string port = std::to_string(free_port(1));
  const std::string both = "WORLD_SIZE=2 RANK=1 MASTER_ADDR=127.0.0.1 MASTER_PORT=" + port + " " + train_command(pair, "") +
                           " > " + scratch("rank1.log") + " 2>&1 & " +
                           train_command(pair, " --world-size 2 --rank 0 --master 127.0.0.1:" + port) + " > " +
                           scratch("rank0.log") + " 2>&1; r=$?; wait; exit $r";
  ASSERT_EQ(exit_status(std::system(("bash -c '" + both + "'").c_str())), 0)
      << read_text(scratch("rank0.log")) << read_text(scratch("rank1.log"));
  // Rank 1 wrote nothing and printed nothing.
  EXPECT_EQ(read_text(scratch("rank1.log")), "");
  EXPECT_TRUE(fs::exists(pair + "/distributed.csv"));

  // Adam divides each step by the gradient's own scale, so a weight whose gradient
  // is near zero may move by up to lr = 1e-3 either way on fp32 noise: compare the
  // whole weight vector. Measured here: 4e-4 relative in the standard layout, 6.8e-3
  // in channels-last (hns train's CPU layout), whose batch-norm kernel rounds
  // otherwise than the synchronised one: one step's gradients still agree to 5e-5
  // of their scale (SummedGradients...ChannelsLast below), so the gap is that noise
  // carried through the steps.
  PolicyNet a = load_checkpoint(single + "/stages/il/last.pt");
  PolicyNet b = load_checkpoint(pair + "/stages/il/last.pt");
  const auto pa = a->named_parameters(), pb = b->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  double diff2 = 0, norm2 = 0;
  for (const auto& item : pa) {
    diff2 += (item.value() - pb[item.key()]).square().sum().item<double>();
    norm2 += item.value().square().sum().item<double>();
  }
  // The trained policy's episodes, saved by eval: learned seekers are controller 2.
  const std::string rollouts = scratch("rollouts.h5");
  ASSERT_EQ(std::system((kHns + " eval --config " + kSmoke + " --setting 2v1 --seeds 1 --episodes 2 --policy " + pair +
                         " --save-rollouts " + rollouts + " > /dev/null 2>&1").c_str()),
            0);
  const DatasetReader saved(rollouts);
  ASSERT_EQ(saved.episodes().size(), 2u);
  for (uint8_t c : saved.read(0).controller) EXPECT_EQ(c, 2);
  // hns info reads the run folder back.
  ASSERT_EQ(std::system((kHns + " info " + pair + " > " + scratch("info.txt")).c_str()), 0);
  const std::string info = read_text(scratch("info.txt"));
  EXPECT_NE(info.find("run: " + pair + " (method il)"), std::string::npos) << info;
  EXPECT_NE(info.find("stage il         done"), std::string::npos) << info;
  EXPECT_NE(info.find("trained with several ranks"), std::string::npos) << info;
  const double relative = std::sqrt(diff2 / norm2);
  EXPECT_LT(relative, 1.5e-2);
  std::printf("weights: relative L2 difference %.3g\n", relative);
}

// One step's gradients: two ranks (threads of this process, each its own Gloo
// group member) with half a batch each against the whole batch in one network,
// in the layout hns train uses on the CPU (channels-last) and in the standard one.
void check_summed_gradients(bool channels_last, int port_offset) {
  torch::manual_seed(4);
  PolicyNet whole(NetKind::Single, 20, 2), halves[2] = {PolicyNet(NetKind::Single, 20, 2), PolicyNet(NetKind::Single, 20, 2)};
  for (auto& h : halves) copy_parameters(*h, *whole);
  torch::Tensor x = torch::rand({8, 20, 32, 32});
  const torch::Tensor target = torch::rand({8, 2}) * 10;
  if (channels_last) {
    x = x.contiguous(torch::MemoryFormat::ChannelsLast);
    to_channels_last(*whole);
    for (auto& h : halves) to_channels_last(*h);
  }
  whole->train();
  torch::Tensor loss = (whole->forward(x) - target).square().sum() / 16.0;
  loss.backward();

  const int port = free_port(port_offset);
  auto rank_step = [&](int rank) {
    DistSpec spec;
    spec.world_size = 2;
    spec.rank = rank;
    spec.master_port = port;
    spec.timeout_s = 60;
    ProcessGroup group(spec);
    const BatchNormGroupScope scope(&group);
    PolicyNet& net = halves[rank];
    net->train();
    const torch::Tensor part = (net->forward(x.slice(0, 4 * rank, 4 * rank + 4)) - target.slice(0, 4 * rank, 4 * rank + 4))
                                   .square()
                                   .sum() / 16.0;
    part.backward();
    for (auto& p : net->parameters()) {
      torch::Tensor g = p.grad();
      group.allreduce_sum(g);
    }
  };
  std::thread other(rank_step, 1);
  rank_step(0);
  other.join();

  const auto expected = whole->named_parameters();
  double worst = 0;
  for (int rank = 0; rank < 2; ++rank) {
    const auto got = halves[rank]->named_parameters();
    for (const auto& item : expected) {
      const torch::Tensor g = item.value().grad(), h = got[item.key()].grad();
      const double scale = g.abs().max().item<double>() + 1e-12;
      worst = std::max(worst, (g - h).abs().max().item<double>() / scale);
      EXPECT_LT((g - h).abs().max().item<double>() / scale, 1e-4) << item.key() << " on rank " << rank;
    }
    const auto stats = whole->named_buffers(), synced = halves[rank]->named_buffers();
    for (const auto& item : stats)
      if (item.value().is_floating_point())
        EXPECT_TRUE(torch::allclose(item.value(), synced[item.key()], 1e-4, 1e-6)) << item.key() << " on rank " << rank;
  }
  std::printf("gradients (%s): largest difference %.3g of the tensor's largest gradient\n",
              channels_last ? "channels-last" : "contiguous", worst);
}

TEST(Distributed, SummedGradientsOfTwoHalvesEqualTheWholeBatchsGradients) { check_summed_gradients(false, 4); }

TEST(Distributed, SummedGradientsOfTwoHalvesEqualTheWholeBatchsGradientsChannelsLast) {
  check_summed_gradients(true, 5);
}

// A rank that dies mid-run ends the others with one line, not a hang; the
// group then resumes the run from its last epoch.
TEST(Distributed, AKilledRankEndsTheOthersWithOneLineAndTheGroupResumes) {
  const std::string out = scratch("killed");
  const std::string master = " --world-size 2 --dist-timeout 30 --master 127.0.0.1:" + std::to_string(free_port(2));
  const std::string err = scratch("killed0.err");
  // Rank 1 is killed once rank 0 has logged its second epoch.
  const std::string run = "(" + train_command(out, master + " --rank 1 train.epochs=8") +
                          " > /dev/null 2>&1 & p=$!; until grep -qs \"epoch 1 \" " + out +
                          "/log.txt; do sleep 0.1; done; kill -9 $p) & " + "timeout 120 " +
                          train_command(out, master + " --rank 0 train.epochs=8") + " > /dev/null 2> " + err +
                          "; r=$?; wait; exit $r";
  const int status = exit_status(std::system(("bash -c '" + run + "'").c_str()));
  const std::string text = read_text(err);
  EXPECT_EQ(status, 2) << text;  // not 124 (the timeout), not a crash
  // Off a terminal, rank 0 prints one line per finished epoch; then the one error line.
  std::istringstream lines(text);
  std::vector<std::string> other;
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("stage il epoch ", 0) != 0) other.push_back(line);
  ASSERT_EQ(other.size(), 1u) << text;
  EXPECT_NE(other[0].find("another rank stopped"), std::string::npos) << text;
  const std::string again = " --resume" + master;
  const std::string resume = train_command(out, again + " --rank 1 train.epochs=8") + " > /dev/null 2>&1 & " +
                             "timeout 300 " + train_command(out, again + " --rank 0 train.epochs=8") + " > " +
                             scratch("resumed.log") + " 2>&1; r=$?; wait; exit $r";
  ASSERT_EQ(exit_status(std::system(("bash -c '" + resume + "'").c_str())), 0) << read_text(scratch("resumed.log"));
  const std::string log = read_text(out + "/log.txt");
  EXPECT_NE(log.find("stage il: resumed after epoch"), std::string::npos) << log;
  EXPECT_NE(log.find("stage il epoch 7 "), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(out + "/policy.pt"));
}

// A rank whose peers never come gives up after --dist-timeout with one line.
TEST(Distributed, ARankLeftAloneGivesUpAfterTheTimeout) {
  const std::string err = scratch("alone.err");
  const std::string run = "timeout 60 " +
                          train_command(scratch("alone"), " --world-size 2 --rank 1 --dist-timeout 3 --master 127.0.0.1:" +
                                                              std::to_string(free_port(3))) +
                          " > /dev/null 2> " + err;
  EXPECT_EQ(exit_status(std::system(run.c_str())), 2);
  const std::string text = read_text(err);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_NE(text.find("cannot join the process group"), std::string::npos) << text;
}

}  // namespace
}  // namespace hns
