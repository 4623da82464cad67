#pragma once
// The seven methods and the stages they train, each described once: the only place
// a method or a stage is named by its string (its folder under stages/, its name in
// logs, checkpoints and train.method).
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/learn/model.hpp"
#include "loss.hpp"

namespace hns {

// Full: the whole network trains; Head: the head only, on frozen features;
// FineTune: the head on D_human's balanced batches.
enum class Mode { Full, Head, FineTune };

enum class StageId { Il, IlLong, Team, Mates, PeTHead, PeN, PeHHead, FineTune };

struct StageDef {
  StageId id = StageId::IlLong;
  std::string name;
  NetKind kind = NetKind::Single;
  int outputs = 2;
  Target target = Target::OwnLong;
  Mode mode = Mode::Full;
};

// FineTune::Required: il-ft, il-long-ft; Expected: the PE methods, which skip it
// only on --no-finetune.
enum class FineTune { None, Required, Expected };

struct MethodDef {
  Method id = Method::PeT;
  std::vector<StageId> stages;  // trained on D_heuristic, in order
  FineTune fine_tune = FineTune::Expected;
  NetKind kind = NetKind::Single;       // the final network
  Target own_target = Target::OwnLong;  // its own-position target (IL: horizon_il), fine-tuning's too
};

// The method train.method names.
const MethodDef& method_def(Method method);
// The method a checkpoint's header names; throws TrainError for an unknown one.
const MethodDef& method_def(const std::string& name);

// A stage as this method and config train it: a head stage that trains its encoders
// too (train.head_encoders) is a full one; fine-tuning takes the method's network
// and target.
StageDef stage_def(StageId id, const MethodDef& method, const TrainConfig& t);
const std::string& stage_name(StageId id);

// The method's stages, with fine-tuning last when there is D_human.
std::vector<StageId> stages_of(const MethodDef& method, bool with_human);

}  // namespace hns
