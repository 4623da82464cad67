// Training samples: the subset, the episode split, fine-tuning's balanced batches,
// guidance minutes, perturbed futures, and the sample stream (every sample once, the
// seed's order whatever the worker count, a streamed run the same on any thread count).
#include "hns/learn/samples.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include "../../src/learn/stream.hpp"
#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"
#include "hns/learn/train.hpp"
#include "hns/util/files.hpp"
#include "learn_helpers.hpp"

namespace hns {
namespace {

TEST(Samples, PerturbedFuturesAreLeftOutAndTheirRecoveriesKept) {
  Config cfg;
  cfg.observation.size = 32;
  EpisodeRecord r = hand_made_episode(30);
  r.obstacles = {};
  for (int t = 10; t < 13; ++t) r.controller[t * 3 + 2] = 3;  // seeker 2 perturbed at steps 10-12
  const SampleSet set = samples_from_records({r}, cfg, 1.0);
  // Steps t whose window [t, t + 5) meets 10..12 (t = 6..12) are gone, for every seeker.
  EXPECT_EQ(set.size_n(), static_cast<size_t>((30 - 7) * 3));
  // With rollout labels the same steps are all kept.
  r.rollout_horizons = {1, 5};
  r.rollout.assign(30 * 3 * 2 * 2, 0.f);
  EXPECT_EQ(samples_from_records({r}, cfg, 1.0).size_n(), static_cast<size_t>(30 * 3));
}
TEST(Samples, AGuidedStepsTargetIsTheClickWhenAsked) {
  EpisodeRecord r = hand_made_episode(20);
  r.controller[4 * 3 + 1] = 1;  // seeker 1 guided at step 4, clicked (7, -9)
  r.waypoint[(4 * 3 + 1) * 2] = 7.f;
  r.waypoint[(4 * 3 + 1) * 2 + 1] = -9.f;
  TrainConfig t;
  t.targets = Targets::Relative;
  const SampleTargets future = make_targets(r, 4, 1, t);
  t.human_target = HumanTarget::Waypoint;
  const SampleTargets click = make_targets(r, 4, 1, t);
  const Vec2 now = r.seeker_pose(4, 1).position;
  EXPECT_FLOAT_EQ(click.own_long[0], float(7 - now.x()));
  EXPECT_FLOAT_EQ(click.own_long[1], float(-9 - now.y()));
  EXPECT_FLOAT_EQ(click.own_il[0], click.own_long[0]);
  EXPECT_NE(future.own_long[0], click.own_long[0]);
  // Steps under the seeker's own control keep where it went.
  TrainConfig paper = t;
  paper.human_target = HumanTarget::Future;
  EXPECT_FLOAT_EQ(make_targets(r, 4, 0, t).own_long[0], make_targets(r, 4, 0, paper).own_long[0]);
}
TEST(Samples, SubsetIsSeededAndAboutTheFraction) {
  int kept = 0;
  for (int t = 0; t < 20000; ++t) kept += in_subset(77, t, t % 3, 0.2, 42);
  EXPECT_NEAR(kept / 20000.0, 0.2, 0.01);
  EXPECT_EQ(in_subset(77, 5, 1, 0.2, 42), in_subset(77, 5, 1, 0.2, 42));
  int differ = 0;
  for (int t = 0; t < 1000; ++t) differ += in_subset(77, t, 0, 0.2, 42) != in_subset(77, t, 0, 0.2, 43);
  EXPECT_GT(differ, 50);
}
TEST(Samples, SplitHoldsOutWholeEpisodesNinetyTen) {
  // 100 episodes of 10 samples each.
  std::vector<int> episode;
  for (int e = 0; e < 100; ++e)
    for (int k = 0; k < 10; ++k) episode.push_back(e);
  const Split s = split_by_episode(episode, 0.1, 42);
  EXPECT_EQ(s.val.size(), 100u);
  EXPECT_EQ(s.train.size(), 900u);
  std::set<size_t> all(s.train.begin(), s.train.end());
  for (size_t v : s.val) EXPECT_TRUE(all.insert(v).second);
  // No episode has samples on both sides.
  std::set<int> train_episodes, val_episodes;
  for (size_t i : s.train) train_episodes.insert(episode[i]);
  for (size_t i : s.val) val_episodes.insert(episode[i]);
  EXPECT_EQ(val_episodes.size(), 10u);
  for (int e : val_episodes) EXPECT_EQ(train_episodes.count(e), 0u);
  EXPECT_EQ(split_by_episode(episode, 0.1, 42).val, s.val);
  EXPECT_NE(split_by_episode(episode, 0.1, 43).val, s.val);
}
TEST(Samples, FineTuningBatchesAreHalfHumanHalfHeuristic) {
  SampleSet set;
  for (int i = 0; i < 300; ++i) set.human.push_back(i % 5 == 0);  // 60 human, 240 heuristic
  set.targets.resize(300);
  std::vector<size_t> pool(300);
  std::iota(pool.begin(), pool.end(), 0);
  const auto steps = balanced_epoch(set, pool, 16, 9);
  EXPECT_EQ(steps.size(), 4u);  // ceil(60 / 16)
  size_t human_total = 0;
  for (const auto& step : steps) {
    EXPECT_EQ(step.human.size(), step.heuristic.size());
    for (size_t i : step.human) EXPECT_TRUE(set.human[i]);
    for (size_t i : step.heuristic) EXPECT_FALSE(set.human[i]);
    human_total += step.human.size();
  }
  EXPECT_EQ(human_total, 60u);
}
// train.guidance_minutes: whole episodes, in turn from each dataset, while the
// sessions' minutes fit; asking for more than was recorded is an error.
TEST(Samples, GuidanceMinutesTakeWholeEpisodesInTurn) {
  const std::vector<std::vector<double>> minutes = {{0.5, 0.25, 0.5}, {0.4, 0.4}};
  std::vector<std::string> paths;
  for (size_t d = 0; d < minutes.size(); ++d) {
    paths.push_back(scratch("minutes_" + std::to_string(d) + ".h5"));
    DatasetWriter w = DatasetWriter::create(paths.back(), "{}");
    for (size_t i = 0; i < minutes[d].size(); ++i) {
      EpisodeRecord r = hand_made_episode(4);
      r.index = static_cast<int>(i);
      r.wall_minutes = minutes[d][i];
      w.write(r);
    }
    w.close();
  }
  // In turn: d0/0 (0.5), d1/0 (0.4), d0/1 (0.25) = 1.15; d1/1 would make 1.55.
  const auto taken = select_episodes(paths, {1.0, 1.2});
  ASSERT_EQ(taken.size(), 3u);
  EXPECT_EQ(taken[0].first, 0u);
  EXPECT_EQ(taken[1].first, 1u);
  EXPECT_EQ(taken[2].first, 0u);
  EXPECT_EQ(select_episodes(paths, {1.0, 2.05}).size(), 5u);
  EXPECT_THROW(select_episodes(paths, {1.0, 2.5}), std::invalid_argument);
  // Without minutes the fraction decides: the first half of each dataset.
  EXPECT_EQ(select_episodes(paths, {0.5, 0.0}).size(), 3u);
}
// A collected D_heuristic at 32 x 32 for the stream tests (made once).
const std::string& stream_dataset(Config& cfg) {
  cfg.sim.time.episode_seconds = 12;
  cfg.observation.size = 32;
  cfg.collect.settings = "3v3";
  cfg.collect.episodes = 5;
  cfg.train.subset = 0.3;
  static const std::string path = [&] {
    const std::string p = scratch("stream.h5");
    collect(cfg, p, false);
    return p;
  }();
  return path;
}

// Every (episode, seeker, step) of a pass with its stack's bytes.
using SampleKey = std::tuple<int, int, int>;
std::map<SampleKey, std::vector<uint8_t>> pass_samples(SampleStream& stream, uint64_t seed, bool shuffle, int batch,
                                                       std::vector<SampleKey>* order = nullptr) {
  std::map<SampleKey, std::vector<uint8_t>> seen;
  stream.for_each_batch(seed, shuffle, batch, [&](const SampleSet& b) {
    EXPECT_LE(b.size_n(), static_cast<size_t>(batch));
    for (size_t i = 0; i < b.size_n(); ++i) {
      const SampleKey key{b.episode[i], b.seeker[i], b.step[i]};
      EXPECT_FALSE(seen.count(key)) << "a sample came twice";
      seen[key].assign(b.stack(i), b.stack(i) + b.stack_bytes);
      if (order) order->push_back(key);
    }
    return true;
  });
  return seen;
}

TEST(Stream, APassHandsEverySampleOnceWithTheStacksOfTheInMemorySet) {
  Config cfg;
  const std::string& data = stream_dataset(cfg);
  const SampleSet memory = load_samples({data}, cfg, {cfg.train.subset, false});
  const EpisodeCatalog catalog = catalog_episodes({data}, cfg, cfg.train.subset);
  EXPECT_EQ(catalog.samples(), static_cast<long>(memory.size_n()));
  SampleStream stream(catalog, catalog.episodes, cfg, cfg.train.subset, 16, 2);
  const auto seen = pass_samples(stream, 7, true, 10);
  ASSERT_EQ(seen.size(), memory.size_n());
  for (size_t i = 0; i < memory.size_n(); ++i) {
    const auto it = seen.find({memory.episode[i], memory.seeker[i], memory.step[i]});
    ASSERT_NE(it, seen.end());
    EXPECT_EQ(0, std::memcmp(it->second.data(), memory.stack(i), memory.stack_bytes));
  }
}
TEST(Stream, TheOrderIsTheSeedsWhateverTheWorkerCount) {
  Config cfg;
  const std::string& data = stream_dataset(cfg);
  const EpisodeCatalog catalog = catalog_episodes({data}, cfg, cfg.train.subset);
  std::vector<SampleKey> one, three, other_seed, in_order;
  SampleStream a(catalog, catalog.episodes, cfg, cfg.train.subset, 32, 1),
      b(catalog, catalog.episodes, cfg, cfg.train.subset, 32, 3);
  pass_samples(a, 11, true, 8, &one);
  pass_samples(b, 11, true, 8, &three);
  pass_samples(a, 12, true, 8, &other_seed);
  pass_samples(a, 0, false, 8, &in_order);
  EXPECT_EQ(one, three);
  EXPECT_NE(one, other_seed);
  // Without shuffling the samples keep the episodes' order, as validation reads them.
  EXPECT_TRUE(std::is_sorted(in_order.begin(), in_order.end(),
                             [](const SampleKey& x, const SampleKey& y) { return std::get<0>(x) < std::get<0>(y); }));
  EXPECT_NE(one, in_order);
}
TEST(Stream, StoppingEarlyEndsThePass) {
  Config cfg;
  const std::string& data = stream_dataset(cfg);
  const EpisodeCatalog catalog = catalog_episodes({data}, cfg, cfg.train.subset);
  SampleStream stream(catalog, catalog.episodes, cfg, cfg.train.subset, 8, 2);
  int batches = 0;
  stream.for_each_batch(3, true, 4, [&](const SampleSet&) { return ++batches < 2; });
  EXPECT_EQ(batches, 2);
}
// A one-epoch IL-Long request on one dataset, on one thread (the runs these tests compare).
TrainRequest one_epoch_il_long(const Config& cfg, const std::string& data) {
  TrainRequest req;
  req.cfg = cfg;
  req.cfg.train.method = Method::IlLong;
  req.cfg.train.epochs = 1;
  req.cfg.train.batch = 16;
  req.cfg.train.threads = 1;
  req.heuristic = {data};
  return req;
}

TEST(Stream, AStreamedRunIsTheSameWhateverTheRenderThreads) {
  Config cfg;
  const std::string& data = stream_dataset(cfg);
  TrainRequest req = one_epoch_il_long(cfg, data);
  req.cfg.train.samples = SampleMode::Stream;
  req.cfg.train.buffer_samples = 40;
  std::vector<std::string> policies;
  for (int workers : {1, 2}) {
    req.cfg.train.stream_workers = workers;
    req.out = scratch("run_stream_" + std::to_string(workers));
    policies.push_back(read_file(train(req)).value());
  }
  EXPECT_EQ(policies[0], policies[1]);
  const std::string log = read_file(req.out + "/log.txt").value();
  EXPECT_NE(log.find("D_heuristic streamed"), std::string::npos) << log;
  EXPECT_NE(log.find("peak RSS"), std::string::npos);
  // The in-memory run of the same config learns from the same samples, in another order.
  req.cfg.train.samples = SampleMode::Memory;
  req.out = scratch("run_memory");
  EXPECT_NE(read_file(train(req)).value(), policies[0]);
}

TEST(Augment, AnAugmentedRunIsTheSameTwiceAndNotThePlainRun) {
  Config cfg;
  const std::string& data = stream_dataset(cfg);
  TrainRequest req = one_epoch_il_long(cfg, data);
  std::vector<std::string> policies;
  for (const char* run : {"dihedral_a", "dihedral_b", "none"}) {
    req.cfg.train.augment = std::string(run) == "none" ? Augment::None : Augment::Dihedral;
    for (const char* samples : {"memory", "stream"}) {
      req.cfg.train.samples = parse_choice<SampleMode>(samples).value();
      req.out = scratch(std::string("run_augment_") + run + "_" + samples);
      policies.push_back(read_file(train(req)).value());
    }
  }
  EXPECT_EQ(policies[0], policies[2]);  // memory, twice
  EXPECT_EQ(policies[1], policies[3]);  // stream, twice
  EXPECT_NE(policies[0], policies[4]);
  EXPECT_NE(policies[1], policies[5]);
}

}  // namespace
}  // namespace hns
