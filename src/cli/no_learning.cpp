// Stands in for learning.cpp in a build without LibTorch (HNS_WITH_TORCH=OFF): each
// learning command and helper says, in one line, that it needs LibTorch.
#include <stdexcept>

#include "support.hpp"

namespace hns::cli {

namespace {
std::string needs_torch(const std::string& what) { return what + " needs a build with LibTorch (HNS_WITH_TORCH=ON)"; }
}  // namespace

bool has_learning() { return false; }

PolicyLoader policy_loader(const Config&) {
  return [](const std::string& run) -> std::shared_ptr<SeekerPolicy> {
    throw std::invalid_argument(run + ": learned policies need a build with LibTorch (HNS_WITH_TORCH=ON)");
  };
}

std::optional<std::string> learning_error(const std::exception&) { return std::nullopt; }

std::vector<std::string> method_stage_order(Method) { return {}; }

std::optional<std::string> checkpoint_header(const std::string&) { return std::nullopt; }

int export_robomimic_file(const std::string&, const std::string&, const Config&, const ExportOptions&) {
  return fail(needs_torch("--format robomimic") + ": it draws hns train's samples");
}

int run_train(const TrainOptions&) { return fail(needs_torch("hns train")); }
int run_bench_train(const BenchTrainOptions&) { return fail(needs_torch("hns bench train")); }
int run_bench_infer(const BenchInferOptions&) { return fail(needs_torch("hns bench infer")); }
int run_quantize(const QuantizeOptions&) { return fail(needs_torch("hns quantize")); }
int run_gradcam(const GradcamOptions&) { return fail(needs_torch("hns analyze gradcam")); }
int run_analyze_targets(const AnalyzeTargetsOptions&) { return fail(needs_torch("hns analyze targets")); }
int run_analyze_guidance(const AnalyzeGuidanceOptions&) { return fail(needs_torch("hns analyze guidance")); }
int run_analyze_team(const AnalyzeTeamOptions&) { return fail(needs_torch("hns analyze team")); }

}  // namespace hns::cli
