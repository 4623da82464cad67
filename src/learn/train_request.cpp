// What a training request may ask for, checked before anything is read or written, and the
// learning rate over a stage: small rules of train.hpp's that need no training state.
#include <cmath>
#include <optional>
#include <string>

#include "autocast.hpp"
#include "hns/learn/errors.hpp"
#include "hns/learn/train.hpp"
#include "methods.hpp"

namespace hns {

double scheduled_lr(const TrainConfig& t, long step, long total, double base) {
  const double lr = base < 0 ? t.lr : base;
  if (t.lr_schedule != LrSchedule::Cosine || total <= 0) return lr;
  return 0.5 * lr * (1.0 + std::cos(M_PI * static_cast<double>(step) / static_cast<double>(total)));
}

void check_train_request(const TrainRequest& r) {
  const std::string method = choice_name(r.cfg.train.method);
  const MethodDef& m = method_def(r.cfg.train.method);
  if (m.fine_tune == FineTune::Required && r.human.empty())
    throw TrainError("method " + method + " fine-tunes on D_human: give --human");
  // A PE method without D_human is not the paper's method: only on request.
  if (m.fine_tune == FineTune::Expected && r.human.empty() && !r.no_finetune)
    throw TrainError("method " + method +
                     " fine-tunes on D_human: give --human, or --no-finetune for its D_heuristic stages only");
  if (r.no_finetune && !r.human.empty()) throw TrainError("--no-finetune and --human: give one of them");
  run_precision(r.cfg.train.precision, std::nullopt, r.cfg.train.device == DeviceKind::Cpu, r.dist.active());  // throws
  if (r.cfg.train.finetune_team && (r.cfg.train.method != Method::PeT || r.cfg.train.pet_head != PetHead::Team))
    throw TrainError("train.finetune_team trains the team head PE-T acts on: it needs train.method=pe-t and "
                     "train.pet_head=team");
  if (r.cfg.train.team_frame == TeamFrame::Own && r.cfg.train.targets != Targets::Relative)
    throw TrainError("train.team_frame=own measures teammates' moves from their own positions: it needs "
                     "train.targets=relative (not " + choice_name(r.cfg.train.targets) + ")");
}

}  // namespace hns
