#include "stage_reuse.hpp"

#include <filesystem>

#include "hns/config/compare.hpp"
#include "hns/learn/precision.hpp"
#include "hns/util/files.hpp"

namespace fs = std::filesystem;

namespace hns {

// The keys a finished D_heuristic stage does not depend on: the method that ran
// it, the fine-tuning settings, the other commands' sections, and what a resume may
// change. Every other key (epochs, subset, observation, ...) must match.
namespace {

std::vector<std::string> stage_free_keys(StageId stage) {
  std::vector<std::string> keys = resume_free_keys();
  keys.insert(keys.end(), {"train.method", "train.finetune_epochs", "train.finetune_lr", "train.human_target", "train.finetune_encoder", "train.human_share", "train.finetune_team", "train.guidance_fraction", "train.guidance_minutes",
                           "collect.", "eval.", "guide."});
  // What PE-T's acting head reads shapes pe-t-head (and fine-tuning) only; the
  // teammates' targets' frame does not shape the stages that never read them.
  if (stage != StageId::PeTHead) keys.push_back("train.pet_head");
  // Whether a head stage trains its encoders shapes only the head stages (and the
  // fine-tuning that starts from them).
  if (stage != StageId::PeTHead && stage != StageId::PeHHead && stage != StageId::FineTune)
    keys.push_back("train.head_encoders");
  if (stage == StageId::Il || stage == StageId::IlLong) keys.push_back("train.team_frame");
  return keys;
}

}  // namespace

// The datasets a stage learned from, one "kind path bytes" line each (stages/NAME/
// inputs.txt): a stage is reused only from a run that trained it on the same files.
std::string stage_inputs(const TrainRequest& r, StageId stage) {
  std::string note;
  auto add = [&](const char* kind, const std::vector<std::string>& paths) {
    for (const auto& p : paths) {
      std::error_code ec;
      const auto bytes = fs::file_size(p, ec);
      note += std::string(kind) + " " + fs::weakly_canonical(p).string() + " " + std::to_string(ec ? 0 : bytes) + "\n";
    }
  };
  // Fine-tuning batches draw from D_human only; the other stages from D_heuristic.
  if (stage == StageId::FineTune)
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
std::optional<std::string> finished_elsewhere(const TrainRequest& r, StageId stage) {
  const bool finetune = stage == StageId::FineTune;
  const std::string config = to_yaml(r.cfg);
  for (const auto& run : r.from) {
    const std::string dir = run + "/stages/" + stage_name(stage);
    if (!fs::exists(dir + "/done")) continue;
    const std::string stored = read_file(run + "/config.yaml").value_or("");
    if (first_config_difference(stored, config, finetune ? resume_free_keys() : stage_free_keys(stage))) continue;
    // The arithmetic it trained in (train.precision=auto resolves by the machine).
    if (const auto kept = read_file(run + "/precision.txt");
        kept &&
        parse_choice<TrainPrecision>(kept->substr(0, kept->find('\n'))) != resolve_precision(r.cfg.train.precision))
      continue;
    const std::optional<std::string> inputs = read_file(dir + "/inputs.txt");
    if (inputs ? *inputs != stage_inputs(r, stage) : finetune) continue;
    return dir;
  }
  return std::nullopt;
}

}  // namespace hns
