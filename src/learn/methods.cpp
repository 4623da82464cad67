#include "methods.hpp"

#include "hns/learn/train.hpp"

namespace hns {

namespace {

// Each stage once: its id, folder name, network, outputs, target and mode.
const std::vector<StageDef>& stage_table() {
  static const std::vector<StageDef> stages{
      {StageId::Il, "il", NetKind::Single, 2, Target::OwnIl, Mode::Full},
      {StageId::IlLong, "il-long", NetKind::Single, 2, Target::OwnLong, Mode::Full},
      {StageId::Team, "team", NetKind::Single, 8, Target::Team, Mode::Full},
      {StageId::Mates, "mates", NetKind::Single, 6, Target::Mates, Mode::Full},
      {StageId::PeTHead, "pe-t-head", NetKind::Single, 2, Target::OwnLong, Mode::Head},
      {StageId::PeN, "pe-n", NetKind::PeN, 2, Target::OwnLong, Mode::Full},
      {StageId::PeHHead, "pe-h-head", NetKind::PeH, 2, Target::OwnLong, Mode::Head},
      {StageId::FineTune, "ft", NetKind::Single, 2, Target::OwnLong, Mode::FineTune},
  };
  return stages;
}

const StageDef& stage_entry(StageId id) {
  for (const auto& s : stage_table())
    if (s.id == id) return s;
  throw TrainError("a stage without a table entry");
}

}  // namespace

// Each method once (its name is train.method's, choices.hpp).
const MethodDef& method_def(Method method) {
  static const std::vector<MethodDef> methods{
      {Method::Il, {StageId::Il}, FineTune::None, NetKind::Single, Target::OwnIl},
      {Method::IlLong, {StageId::IlLong}, FineTune::None},
      {Method::IlFt, {StageId::Il}, FineTune::Required, NetKind::Single, Target::OwnIl},
      {Method::IlLongFt, {StageId::IlLong}, FineTune::Required},
      {Method::PeT, {StageId::Team, StageId::PeTHead}, FineTune::Expected},
      {Method::PeN, {StageId::Mates, StageId::PeN}, FineTune::Expected, NetKind::PeN},
      {Method::PeH, {StageId::IlLong, StageId::Mates, StageId::PeHHead}, FineTune::Expected, NetKind::PeH},
  };
  for (const auto& m : methods)
    if (m.id == method) return m;
  throw TrainError("a method without a table entry");
}

const MethodDef& method_def(const std::string& name) {
  const std::optional<Method> method = parse_choice<Method>(name);
  if (!method) throw TrainError("unknown method '" + name + "'");
  return method_def(*method);
}

const std::string& stage_name(StageId id) { return stage_entry(id).name; }

StageDef stage_def(StageId id, const MethodDef& method, const TrainConfig& t) {
  StageDef s = stage_entry(id);
  if (s.mode == Mode::Head && t.head_encoders == HeadEncoders::Trained) s.mode = Mode::Full;
  if (id == StageId::FineTune) {
    s.kind = method.kind;
    s.target = method.own_target;
  }
  // train.pet_head = team: PE-T acts through PE-N's network, its network A the team
  // stage's encoder and head (pe-t-head and its fine-tuning).
  const bool pet = id == StageId::PeTHead || (id == StageId::FineTune && method.id == Method::PeT);
  if (pet && t.pet_head == PetHead::Team) s.kind = NetKind::PeN;
  return s;
}

std::vector<StageId> stages_of(const MethodDef& method, bool with_human) {
  std::vector<StageId> stages = method.stages;
  if (method.fine_tune != FineTune::None && with_human) stages.push_back(StageId::FineTune);
  return stages;
}

std::vector<std::string> method_stages(Method method, bool with_human) {
  std::vector<std::string> names;
  for (StageId id : stages_of(method_def(method), with_human)) names.push_back(stage_name(id));
  return names;
}

}  // namespace hns
