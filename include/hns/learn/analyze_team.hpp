#pragma once
// `hns analyze team`: what a team stage (PE-T's, or PE-N's and PE-H's teammate
// network) learned of the teammates, slot by slot (own, nearest teammate, ...), on
// the held-out episodes of the run's own split, against baselines that see no map:
// - standing still: every seeker stays where it is (a predicted move of 0);
// - constant velocity: every seeker keeps its last second's displacement;
// and the bound "own map": for a teammate, the same network's own-slot prediction
// from that teammate's own observation at the same step (the samples matched by
// episode, step and seeker), what it does for a seeker whose map it sees.
//
// Works with samples.hpp (the samples and their team pairs) and the checkpoint's
// network; errors are in the labels' units (m, or unit vectors for
// train.targets=direction), in the frame train.team_frame gives the teammates.
#include <array>
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/learn/samples.hpp"

namespace hns {

// One team slot (0: the seeker itself, k: its k-th nearest teammate); NaN where a
// measure has no sample (or the network has no such slot: PE-N's teammate network
// predicts no own move, so it gives no network error there and no bound anywhere).
struct TeamSlot {
  long samples = 0;  // held-out samples with a real seeker in this slot
  double network = 0, standing_still = 0, constant_velocity = 0;
  double own_map_bound = 0;     // on the bound_samples only
  long bound_samples = 0;       // the slot's samples whose teammate is a sample too
  double network_on_bound = 0;  // the network's error on those same samples
};

struct TeamReport {
  std::string checkpoint, stage;  // the network measured
  long samples = 0;
  int episodes = 0;
  std::vector<TeamSlot> slots;  // own, teammate 1, 2, 3
};

// The measures of given predictions: predicted[p] holds the 4 slots' predicted
// pairs of sample pool[p] as the network writes its team targets (NaN for a slot it
// does not predict); records[set.episode[i]] is sample i's episode.
std::vector<TeamSlot> team_slots(const SampleSet& set, const std::vector<EpisodeRecord>& records,
                                 const std::vector<size_t>& pool, const std::vector<std::array<float, 8>>& predicted,
                                 const TrainConfig& t);

// A run folder's team network (stages/team/best.pt, else stages/mates/best.pt) or a
// team checkpoint, on the held-out episodes of `data` (the run's datasets in its
// order: train.subset, val_fraction and seed split them as hns train did). Throws
// TrainError for a run or checkpoint without a team stage.
TeamReport analyze_team(const std::string& run_or_checkpoint, const std::vector<std::string>& data, const Config& cfg);

// The report as CSV: slot,samples,network_m,standing_still_m,constant_velocity_m,
// own_map_bound_m,bound_samples (a NaN is an empty field).
std::string team_report_csv(const TeamReport& r);

// The slots' names: own, teammate 1, teammate 2, teammate 3.
const char* team_slot_name(size_t slot);

}  // namespace hns
